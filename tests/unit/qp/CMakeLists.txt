mrnav_unit_test(NAME qp SOURCES problem_builder_test.cpp solver_test.cpp DEPS mrnav::qp)
