mrnav_library(NAME geometry
  SOURCES aligned_box.cpp hyperplane.cpp convex_polytope.cpp
  PUBLIC_DEPS mrnav::core)
