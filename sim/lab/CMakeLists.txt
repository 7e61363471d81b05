mrnav_library(NAME lab
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/sim
  SOURCES simulation.cpp async_simulation.cpp run_support.cpp obstacle_world.cpp experiment.cpp report.cpp scene_recording.cpp
  PUBLIC_DEPS mrnav::metrics mrnav::recording mrnav::scenario mrnav::dynamics mrnav::prediction mrnav::planning mrnav::planners mrnav::dsht mrnav::comm mrnav::map mrnav::core yaml-cpp
  PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
