# Service skeleton (services/service_kit) and what the launcher's fault handling relies on
# (docs/faults.md).
mrnav_unit_test(NAME service_kit
  SOURCES
    restart_config_test.cpp
    restarted_planner_test.cpp
    start_check_test.cpp
  DEPS
    mrnav::service
    mrnav::dsht)
