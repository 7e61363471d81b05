mrnav_unit_test(NAME scenario
  SOURCES scenario_test.cpp planner_setup_test.cpp
  DEPS mrnav::scenario mrnav::search mrnav::map)
