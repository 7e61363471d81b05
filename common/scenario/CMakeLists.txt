mrnav_library(NAME scenario
  SOURCES scenario.cpp world_config.cpp desired.cpp run_setup.cpp planner_setup.cpp
  PUBLIC_DEPS mrnav::core mrnav::geometry mrnav::splines mrnav::planning mrnav::planners mrnav::prediction mrnav::map yaml-cpp
  PRIVATE_DEPS mrnav::search mrnav::comm)
