# mrnav-report: a recording (tools/record) -> summary.json with the batch lab's metric keys
# (docs/lab.md) plus a `stack` section (docs/deploy.md, "Reports").
if(TARGET mrnav-report)
  return()
endif()
mrnav_executable(NAME mrnav-report
  SOURCES main.cpp recording_report.cpp
  DEPS mrnav::record mrnav::service mrnav::lab mrnav::scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(mrnav-report PRIVATE ${PROJECT_SOURCE_DIR}/tools)
