mrnav_unit_test(NAME collision
  SOURCES separating_hyperplane_test.cpp intersection_test.cpp convex_hull_test.cpp
  DEPS mrnav::collision mrnav::qp)
