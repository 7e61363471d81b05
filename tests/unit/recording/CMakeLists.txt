mrnav_unit_test(NAME recording
  SOURCES mcap_writer_test.cpp mcap_recovery_test.cpp scene_test.cpp trajectory_json_test.cpp
  DEPS mrnav::recording nlohmann_json::nlohmann_json)
