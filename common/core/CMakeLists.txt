mrnav_library(NAME core
  SOURCES demand.cpp stop_condition.cpp config.cpp
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp)
