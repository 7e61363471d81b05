mrnav_unit_test(NAME metrics
  SOURCES metrics_test.cpp
  DEPS mrnav::metrics mrnav::scenario)
