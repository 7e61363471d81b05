mrnav_unit_test(NAME control
  SOURCES allocation_test.cpp lee_controller_test.cpp projection_qp_test.cpp sbc_test.cpp
  DEPS mrnav::control mrnav::qp)
