mrnav_unit_test(NAME splines
  SOURCES bezier_test.cpp linear_maps_test.cpp piecewise_bezier_test.cpp
  DEPS mrnav::splines)
