# mrnav-dds-probe: a stand-alone participant that listens to or injects into a running stack
# (security system tests, docs/security.md).
mrnav_executable(NAME mrnav-dds-probe
  SOURCES main.cpp
  DEPS mrnav::dds CLI11::CLI11 nlohmann_json::nlohmann_json)
