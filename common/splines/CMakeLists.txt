mrnav_library(NAME splines
  SOURCES bezier.cpp piecewise_bezier.cpp
  PUBLIC_DEPS mrnav::core)
