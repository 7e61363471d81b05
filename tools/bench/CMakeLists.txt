if(MRNAV_BUILD_BENCHMARKS)
  set(MRNAV_BENCH_SOURCES)
  foreach(src IN ITEMS bench_qp.cpp bench_svm.cpp bench_map.cpp)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      list(APPEND MRNAV_BENCH_SOURCES ${src})
    endif()
  endforeach()
  mrnav_executable(NAME mrnav-bench-kernel SOURCES ${MRNAV_BENCH_SOURCES} DEPS mrnav::qp mrnav::map mrnav::collision benchmark::benchmark benchmark::benchmark_main)
  # Controller, safety filter and world dynamics (docs/results/control.md).
  mrnav_executable(NAME mrnav-bench-control SOURCES bench_control.cpp
    DEPS mrnav::control benchmark::benchmark benchmark::benchmark_main)
endif()
