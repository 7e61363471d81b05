# Service skeleton shared by every MRNAV process (docs/deploy.md): arguments, configuration,
# logging, signals, exit codes, lifecycle events and inbound-sample monitoring.
# Headers are included as "service_kit/<file>.hpp".
mrnav_library(NAME service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES
    options.cpp
    stack_config.cpp
    logging.cpp
    shutdown.cpp
    monitor.cpp
    lifecycle.cpp
    trace.cpp
    teammates.cpp
    dsht_guard.cpp
    start_check.cpp
    service_main.cpp
  PUBLIC_DEPS mrnav::dsht mrnav::dds mrnav::scenario mrnav::dynamics mrnav::control mrnav::prediction mrnav::core spdlog::spdlog
  PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json)
