# Collision, goal and deadlock accounting shared by the batch lab and the world processes.
mrnav_library(NAME metrics
  SOURCES metrics.cpp
  PUBLIC_DEPS mrnav::scenario mrnav::geometry mrnav::splines mrnav::map mrnav::core)
