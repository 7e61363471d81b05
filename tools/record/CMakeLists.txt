# mrnav-record: subscribes to every topic of a domain and writes a JSON-lines recording
# (docs/deploy.md, "Recordings").
mrnav_library(NAME record
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/tools
  SOURCES sample_json.cpp sinks.cpp recorder.cpp
  PUBLIC_DEPS mrnav::service mrnav::dds mrnav::recording mrnav::scenario nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-record SOURCES main.cpp DEPS mrnav::record CLI11::CLI11)
# tools/CMakeLists.txt lists the tools it adds; the report tool is built with the recorder it
# reads until it is listed there itself.
if(NOT TARGET mrnav-report AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../report/CMakeLists.txt)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../report ${CMAKE_CURRENT_BINARY_DIR}/report)
endif()
