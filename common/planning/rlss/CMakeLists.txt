mrnav_library(NAME rlss
  SOURCES
    collision_queries.cpp
    goal_selection.cpp
    discrete_search.cpp
    teammate_planes.cpp
    trajectory_optimization.cpp
    temporal_rescaling.cpp
    rlss_planner.cpp
  PUBLIC_DEPS mrnav::planning mrnav::qp mrnav::collision mrnav::map)
set_property(GLOBAL APPEND PROPERTY MRNAV_PLANNER_TARGETS mrnav::rlss)
