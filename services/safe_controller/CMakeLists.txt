# Safe controller process (App. C.6): Lee controller + safety barrier certificates over DDS.
mrnav_library(NAME safe_controller_service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES safe_controller.cpp
  PUBLIC_DEPS mrnav::service mrnav::control mrnav::scenario mrnav::dds
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-safe-controller SOURCES main.cpp DEPS mrnav::safe_controller_service)
