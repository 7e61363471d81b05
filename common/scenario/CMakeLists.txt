mrnav_library(NAME scenario
  SOURCES scenario.cpp desired.cpp run_setup.cpp planner_setup.cpp
  PUBLIC_DEPS mrnav::core mrnav::geometry mrnav::splines mrnav::planning mrnav::planners mrnav::map yaml-cpp
  PRIVATE_DEPS mrnav::search)
