mrnav_library(NAME lab
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/sim
  SOURCES metrics.cpp planner_factory.cpp simulation.cpp experiment.cpp report.cpp scene_recording.cpp
  PUBLIC_DEPS mrnav::recording mrnav::scenario mrnav::planning mrnav::map mrnav::core yaml-cpp
  PRIVATE_DEPS mrnav::rlss mrnav::bvc nlohmann_json::nlohmann_json Threads::Threads)
