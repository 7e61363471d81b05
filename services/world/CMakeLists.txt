# World process: a thin adapter over the world dynamics (sim/dynamics; docs/deploy.md, docs/physics.md).
mrnav_library(NAME world_service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES world_service.cpp
  PUBLIC_DEPS mrnav::service mrnav::dynamics mrnav::metrics mrnav::scenario mrnav::dds
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-world SOURCES main.cpp DEPS mrnav::world_service)
