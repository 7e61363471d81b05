# Quadrotor control (Ch. 7.2.3, App. C.6): rotor allocation, Lee geometric controller, safety
# barrier certificates, and the rigid-body reference model the tests and benchmarks fly.
mrnav_library(NAME control
  SOURCES allocation.cpp lee_controller.cpp projection_qp.cpp sbc.cpp reference_model.cpp
  PUBLIC_DEPS mrnav::core mrnav::qp)
