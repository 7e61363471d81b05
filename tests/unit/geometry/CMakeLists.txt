mrnav_unit_test(NAME geometry
  SOURCES aligned_box_test.cpp hyperplane_test.cpp convex_polytope_test.cpp
  DEPS mrnav::geometry)
