# Kinematic world process: robots follow their active trajectories exactly (docs/deploy.md).
mrnav_library(NAME world_service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES kinematic_world.cpp
  PUBLIC_DEPS mrnav::service mrnav::metrics mrnav::scenario mrnav::dds
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-world SOURCES main.cpp DEPS mrnav::world_service)
