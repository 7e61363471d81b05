# Medium-horizon planner process (App. C.5): the scenario's planner over DDS (docs/deploy.md).
mrnav_library(NAME mhp_service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES planner_service.cpp
  PUBLIC_DEPS mrnav::service mrnav::planning mrnav::scenario mrnav::dds mrnav::dds_prediction
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-medium-horizon-planner SOURCES main.cpp DEPS mrnav::mhp_service)
