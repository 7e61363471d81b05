mrnav_unit_test(NAME qp SOURCES captured_problem_test.cpp problem_builder_test.cpp solver_test.cpp DEPS mrnav::qp)
