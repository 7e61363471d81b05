mrnav_unit_test(NAME comm
  SOURCES medium_test.cpp
  DEPS mrnav::comm)
