mrnav_executable(NAME mrnav-experiment
  SOURCES main.cpp commands.cpp
  DEPS mrnav::lab mrnav::scenario mrnav::core CLI11::CLI11)
target_compile_definitions(mrnav-experiment PRIVATE
  MRNAV_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_trajectories.py")
