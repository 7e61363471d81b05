mrnav_library(NAME bvc
  SOURCES buffered_voronoi.cpp integrator_mpc.cpp ebvc_planner.cpp bvc_planner.cpp
  PUBLIC_DEPS mrnav::planning mrnav::qp mrnav::map)
set_property(GLOBAL APPEND PROPERTY MRNAV_PLANNER_TARGETS mrnav::bvc)
