mrnav_unit_test(NAME planning
  SOURCES
    rlss_test.cpp
    rlss_goal_selection_test.cpp
    rlss_discrete_search_test.cpp
    rlss_trajectory_optimization_test.cpp
    rlss_temporal_rescaling_test.cpp
    rlss_teammate_planes_test.cpp
    rlss_teammate_plane_pruning_test.cpp
    ebvc_test.cpp
    planner_conformance_test.cpp
    plan_history_test.cpp
    teammate_inflation_test.cpp
  DEPS
    mrnav::rlss
    mrnav::bvc
    mrnav::planners)
mrnav_unit_test(NAME dsht
  SOURCES
    dsht_test.cpp
    dsht_property_test.cpp
    dsht_detection_frames_test.cpp
  DEPS
    mrnav::dsht)
