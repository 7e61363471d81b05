mrnav_library(NAME collision
  SOURCES separating_hyperplane.cpp intersection.cpp detail/gjk.cpp
  PUBLIC_DEPS mrnav::geometry
  PRIVATE_DEPS fcl)
# svm(a, b) and svm(b, a) must agree bit for bit (Def. 9): forbid compiler-chosen fused
# multiply-adds so that the rounding of every expression is fixed by the source.
target_compile_options(mrnav_collision PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
