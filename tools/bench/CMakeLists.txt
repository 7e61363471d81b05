if(MRNAV_BUILD_BENCHMARKS)
  set(MRNAV_BENCH_SOURCES)
  foreach(src IN ITEMS bench_qp.cpp bench_svm.cpp bench_map.cpp)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      list(APPEND MRNAV_BENCH_SOURCES ${src})
    endif()
  endforeach()
  mrnav_executable(NAME mrnav-bench-kernel SOURCES ${MRNAV_BENCH_SOURCES} DEPS mrnav::qp mrnav::map mrnav::collision benchmark::benchmark benchmark::benchmark_main)
  # Controller, safety filter and world dynamics (docs/results/control.md).
  mrnav_executable(NAME mrnav-bench-control SOURCES bench_control.cpp bench_world.cpp bench_checkpoint.cpp
    DEPS mrnav::control mrnav::dynamics mrnav::scenario benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(mrnav-bench-control PRIVATE MRNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mrnav_executable(NAME mrnav-bench-dsht SOURCES bench_dsht.cpp DEPS mrnav::dsht benchmark::benchmark benchmark::benchmark_main)
  # Behaviour predictors of dynamic obstacles (docs/results/prediction.md).
  mrnav_executable(NAME mrnav-bench-prediction SOURCES bench_prediction.cpp
    DEPS mrnav::prediction benchmark::benchmark benchmark::benchmark_main)
  # One DREAM plan() in a forest with 15 dynamic obstacles (docs/dream.md).
  mrnav_executable(NAME mrnav-bench-dream SOURCES bench_dream.cpp
    DEPS mrnav::dream mrnav::map mrnav::prediction benchmark::benchmark benchmark::benchmark_main)
endif()
