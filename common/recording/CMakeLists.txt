# MCAP files and Foxglove scenes of runs (docs/viewer.md).
mrnav_library(NAME recording
  SOURCES mcap_writer.cpp mcap_recovery.cpp scene.cpp trajectory_json.cpp
  PUBLIC_DEPS mrnav::splines mrnav::geometry mrnav::core nlohmann_json::nlohmann_json)
