mrnav_library(NAME dream
  SOURCES
    sweep_collision.cpp
    goal_selection.cpp
    discrete_search.cpp
    trajectory_optimization.cpp
    dream_planner.cpp
  PUBLIC_DEPS mrnav::planning mrnav::qp mrnav::collision mrnav::map
  PRIVATE_DEPS mrnav::rlss)
set_property(GLOBAL APPEND PROPERTY MRNAV_PLANNER_TARGETS mrnav::dream)
