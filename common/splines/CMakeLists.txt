mrnav_library(NAME splines
  SOURCES bezier.cpp piecewise_bezier.cpp timed_trajectory.cpp
  PUBLIC_DEPS mrnav::core)
