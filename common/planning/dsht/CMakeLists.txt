mrnav_library(NAME dsht
  SOURCES mutual_separation.cpp dsht_config.cpp hyperplane_trajectories.cpp detection_frames.cpp
  PUBLIC_DEPS mrnav::planning mrnav::collision mrnav::core)
