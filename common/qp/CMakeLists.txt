mrnav_library(NAME qp
  SOURCES qp.cpp alglib_solver.cpp mrnav_ipm.cpp
  PUBLIC_DEPS mrnav::core
  PRIVATE_DEPS mrnav_ext::alglib)
