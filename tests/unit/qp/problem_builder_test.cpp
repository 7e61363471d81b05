#include "qp/qp.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace mrnav::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ProblemBuilder, OffDiagonalHessianEntryIsMirrored) {
  ProblemBuilder b(2);
  b.addHessian(0, 1, 3.0);
  b.addHessian(1, 1, 2.0);
  const Problem p = b.build();
  EXPECT_DOUBLE_EQ(p.hessian.coeff(0, 1), 3.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(1, 0), 3.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(1, 1), 2.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(0, 0), 0.0);
}

TEST(ProblemBuilder, HessianBlocksAndLinearTermsAccumulate) {
  ProblemBuilder b(3);
  MatrixX block(2, 2);
  block << 2.0, 1.0, 1.0, 4.0;
  b.addHessianBlock({0, 2}, block);
  b.addHessianBlock({0, 2}, block);
  b.addLinear(1, 1.5);
  b.addLinear(1, 0.5);
  const Problem p = b.build();
  EXPECT_DOUBLE_EQ(p.hessian.coeff(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(0, 2), 2.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(2, 0), 2.0);
  EXPECT_DOUBLE_EQ(p.hessian.coeff(2, 2), 8.0);
  EXPECT_DOUBLE_EQ(p.linear[1], 2.0);
}

TEST(ProblemBuilder, RowsGetConsecutiveIndicesAndDefaultBoundsAreFree) {
  ProblemBuilder b(2);
  EXPECT_EQ(b.addRow({0, 1}, {1.0, 1.0}, 0.0, 1.0), 0);
  EXPECT_EQ(b.addRow({1}, {2.0}, -kInf, 3.0), 1);
  b.setBounds(0, -1.0, 1.0);
  const Problem p = b.build();
  EXPECT_EQ(p.numConstraints(), 2);
  EXPECT_EQ(p.numVariables(), 2);
  EXPECT_DOUBLE_EQ(p.constraints.coeff(1, 1), 2.0);
  EXPECT_DOUBLE_EQ(p.upper[1], 3.0);
  EXPECT_DOUBLE_EQ(p.var_lower[0], -1.0);
  EXPECT_EQ(p.var_lower[1], -kInf);
  EXPECT_EQ(p.var_upper[1], kInf);
}

TEST(ProblemBuilder, RejectsOutOfRangeIndicesAndMismatchedRows) {
  ProblemBuilder b(2);
  EXPECT_THROW(b.addHessian(0, 2, 1.0), std::out_of_range);
  EXPECT_THROW(b.addLinear(-1, 1.0), std::out_of_range);
  EXPECT_THROW(b.addRow({0, 1}, {1.0}, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(b.addRow({5}, {1.0}, 0.0, 1.0), std::out_of_range);
  EXPECT_THROW(b.setBounds(2, 0.0, 1.0), std::out_of_range);
  MatrixX asymmetric(2, 2);
  asymmetric << 1.0, 2.0, 0.0, 1.0;
  EXPECT_THROW(b.addHessianBlock({0, 1}, asymmetric), std::invalid_argument);
  EXPECT_THROW(b.addHessianBlock({0}, asymmetric), std::invalid_argument);
  EXPECT_THROW(ProblemBuilder(0), std::invalid_argument);
}

TEST(Problem, ObjectiveAndViolation) {
  ProblemBuilder b(2);
  b.addHessian(0, 0, 2.0);
  b.addLinear(1, -1.0);
  b.addRow({0, 1}, {1.0, 1.0}, 1.0, 2.0);
  b.setBounds(1, 0.0, 0.5);
  const Problem p = b.build();
  const VectorX x = (VectorX(2) << 3.0, 1.0).finished();
  EXPECT_DOUBLE_EQ(p.objective(x), 0.5 * 2.0 * 9.0 - 1.0);
  EXPECT_DOUBLE_EQ(p.maxViolation(x), 2.0);  // row: 4 > 2
  const VectorX feasible = (VectorX(2) << 1.0, 0.25).finished();
  EXPECT_DOUBLE_EQ(p.maxViolation(feasible), 0.0);
  EXPECT_EQ(p.maxViolation(VectorX::Zero(3)), kInf);
}

TEST(Backend, NamesRoundTrip) {
  for (Backend b : {Backend::kAlglibSparseIpm, Backend::kAlglibDenseIpm, Backend::kAlglibDenseAul,
                    Backend::kMrnavIpm}) {
    Backend parsed = Backend::kAlglibDenseAul;
    if (b == Backend::kAlglibDenseAul) {
      parsed = Backend::kAlglibSparseIpm;
    }
    ASSERT_TRUE(parseEnum(toString(b), parsed));
    EXPECT_EQ(parsed, b);
  }
  Backend untouched = Backend::kAlglibDenseIpm;
  EXPECT_FALSE(parseEnum("osqp", untouched));
  EXPECT_EQ(untouched, Backend::kAlglibDenseIpm);
  EXPECT_STREQ(toString(Status::kInfeasible), "infeasible");
}

TEST(MakeSolver, RejectsInvalidSettings) {
  SolverSettings s;
  s.tolerance = 0.0;
  EXPECT_THROW((void)makeSolver(s), std::invalid_argument);
  s = SolverSettings();
  s.max_iterations = -1;
  EXPECT_THROW((void)makeSolver(s), std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::qp
