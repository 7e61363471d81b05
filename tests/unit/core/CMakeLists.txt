mrnav_unit_test(NAME core SOURCES config_test.cpp stop_condition_test.cpp DEPS mrnav::core)
