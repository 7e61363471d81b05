# mrnav-report's recording analysis (tools/report/recording_report.cpp), built into the test.
if(NOT TARGET mrnav-report)
  return()
endif()
mrnav_unit_test(NAME report
  SOURCES latency_test.cpp collision_durations_test.cpp ${PROJECT_SOURCE_DIR}/tools/report/recording_report.cpp
  DEPS mrnav::record mrnav::service mrnav::lab mrnav::scenario nlohmann_json::nlohmann_json)
if(TARGET mrnav-test-report)
  target_include_directories(mrnav-test-report PRIVATE ${PROJECT_SOURCE_DIR}/tools)
endif()
