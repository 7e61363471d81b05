# mrnav-record's sinks (tools/record/sinks.cpp).
if(NOT TARGET mrnav::record)
  return()
endif()
mrnav_unit_test(NAME record
  SOURCES mcap_sink_test.cpp
  DEPS mrnav::record mrnav::recording mrnav::scenario nlohmann_json::nlohmann_json)
target_compile_definitions(mrnav-test-record PRIVATE MRNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
