mrnav_library(NAME search
  SOURCES grid_path.cpp
  PUBLIC_DEPS mrnav::geometry mrnav::core
  PRIVATE_DEPS mrnav::map)
