#include "splines/piecewise_bezier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "spline_test_support.hpp"

namespace mrnav::splines {
namespace {

using testing::CurveSampler;

PiecewiseBezier splitInto(const Bezier& curve, const std::vector<double>& cuts) {
  PiecewiseBezier result;
  Bezier rest = curve;
  double consumed = 0.0;
  for (const double cut : cuts) {
    auto [left, right] = rest.split(cut - consumed);
    result.append(left);
    rest = right;
    consumed = cut;
  }
  result.append(rest);
  return result;
}

TEST(PiecewiseBezier, DefaultIsEmptyWithZeroDuration) {
  const PiecewiseBezier trajectory;
  EXPECT_TRUE(trajectory.empty());
  EXPECT_EQ(trajectory.size(), 0U);
  EXPECT_DOUBLE_EQ(trajectory.duration(), 0.0);
  EXPECT_DOUBLE_EQ(trajectory.maxDerivativeNormBound(1), 0.0);
  EXPECT_DOUBLE_EQ(trajectory.continuityError(2), 0.0);
}

TEST(PiecewiseBezier, RejectsQueriesOnEmptyTrajectory) {
  const PiecewiseBezier trajectory;
  EXPECT_THROW((void)trajectory.locate(0.0), std::invalid_argument);
  EXPECT_THROW((void)trajectory.eval(0.0), std::invalid_argument);
  EXPECT_THROW((void)trajectory.piece(0), std::out_of_range);
}

TEST(PiecewiseBezier, DurationIsSumOfPieceDurations) {
  CurveSampler sampler(31);
  const PiecewiseBezier trajectory(
      {sampler.curve(3, 1.0), sampler.curve(5, 0.5), sampler.curve(1, 2.0)});
  EXPECT_EQ(trajectory.size(), 3U);
  EXPECT_DOUBLE_EQ(trajectory.duration(), 3.5);
}

TEST(PiecewiseBezier, LocateFindsPieceAndLocalTime) {
  CurveSampler sampler(32);
  const PiecewiseBezier trajectory(
      {sampler.curve(3, 1.0), sampler.curve(5, 0.5), sampler.curve(1, 2.0)});
  auto [index, local] = trajectory.locate(0.25);
  EXPECT_EQ(index, 0U);
  EXPECT_DOUBLE_EQ(local, 0.25);
  std::tie(index, local) = trajectory.locate(1.25);
  EXPECT_EQ(index, 1U);
  EXPECT_DOUBLE_EQ(local, 0.25);
  std::tie(index, local) = trajectory.locate(2.0);
  EXPECT_EQ(index, 2U);
  EXPECT_DOUBLE_EQ(local, 0.5);
}

TEST(PiecewiseBezier, LocateAssignsBoundaryToLaterPieceAndEndToLastPiece) {
  CurveSampler sampler(33);
  const PiecewiseBezier trajectory({sampler.curve(3, 1.0), sampler.curve(2, 1.0)});
  auto [index, local] = trajectory.locate(1.0);
  EXPECT_EQ(index, 1U);
  EXPECT_DOUBLE_EQ(local, 0.0);
  std::tie(index, local) = trajectory.locate(2.0);
  EXPECT_EQ(index, 1U);
  EXPECT_DOUBLE_EQ(local, 1.0);
}

TEST(PiecewiseBezier, LocateClampsOutsideDuration) {
  CurveSampler sampler(34);
  const PiecewiseBezier trajectory({sampler.curve(3, 1.0), sampler.curve(2, 1.5)});
  auto [index, local] = trajectory.locate(-3.0);
  EXPECT_EQ(index, 0U);
  EXPECT_DOUBLE_EQ(local, 0.0);
  std::tie(index, local) = trajectory.locate(10.0);
  EXPECT_EQ(index, 1U);
  EXPECT_DOUBLE_EQ(local, 1.5);
}

TEST(PiecewiseBezier, EvalAndDerivativeUseActivePiece) {
  CurveSampler sampler(35);
  const Bezier a = sampler.curve(4, 1.0);
  const Bezier b = sampler.curve(6, 2.0);
  const PiecewiseBezier trajectory({a, b});
  EXPECT_EQ(trajectory.eval(0.4), a.eval(0.4));
  EXPECT_EQ(trajectory.eval(1.7), b.eval(0.7));
  EXPECT_EQ(trajectory.derivative(1.7, 2), b.derivative(0.7, 2));
  EXPECT_EQ(trajectory.eval(5.0), b.eval(2.0));
  EXPECT_EQ(trajectory.eval(-1.0), a.eval(0.0));
}

TEST(PiecewiseBezier, SplitCurveIsContinuousToEveryOrder) {
  CurveSampler sampler(36);
  const Bezier curve = sampler.curve(9, 3.0);
  const PiecewiseBezier trajectory = splitInto(curve, {0.5, 1.2, 2.4});
  ASSERT_EQ(trajectory.size(), 4U);
  EXPECT_NEAR(trajectory.duration(), 3.0, 1e-12);
  EXPECT_LT(trajectory.continuityError(1),
            1e-12 * std::max(1.0, trajectory.maxDerivativeNormBound(1)));
  // Rounding in the pieces' control points is amplified by 1 / T^k, so pieces stay >= 0.5 s.
  EXPECT_LT(trajectory.continuityError(4),
            1e-11 * std::max(1.0, trajectory.maxDerivativeNormBound(4)));
  for (int s = 0; s <= 30; ++s) {
    const double t = 3.0 * s / 30.0;
    EXPECT_LT((trajectory.eval(t) - curve.eval(t)).norm(), 1e-12);
    EXPECT_LT((trajectory.derivative(t, 1) - curve.derivative(t, 1)).norm(), 1e-9);
  }
}

TEST(PiecewiseBezier, ContinuityErrorMeasuresLargestDerivativeJump) {
  // Position continuous; velocity jumps from (1,0,0) to (0,2,0).
  const Bezier a(Points{Vector3::Zero(), Vector3(1, 0, 0)}, 1.0);
  const Bezier b(Points{Vector3(1, 0, 0), Vector3(1, 2, 0)}, 1.0);
  const PiecewiseBezier trajectory({a, b});
  EXPECT_DOUBLE_EQ(trajectory.continuityError(0), 0.0);
  EXPECT_NEAR(trajectory.continuityError(1), std::sqrt(5.0), 1e-15);
  EXPECT_THROW((void)trajectory.continuityError(-1), std::invalid_argument);
}

TEST(PiecewiseBezier, MaxDerivativeNormBoundIsMaximumOverPieces) {
  const Bezier slow(Points{Vector3::Zero(), Vector3(1, 0, 0)}, 1.0);
  const Bezier fast(Points{Vector3(1, 0, 0), Vector3(4, 0, 0)}, 1.0);
  const PiecewiseBezier trajectory({slow, fast});
  EXPECT_DOUBLE_EQ(trajectory.maxDerivativeNormBound(1), 3.0);
}

TEST(PiecewiseBezier, AppendExtendsDurationAndLocation) {
  CurveSampler sampler(37);
  PiecewiseBezier trajectory;
  trajectory.append(sampler.curve(2, 1.0));
  trajectory.append(sampler.curve(3, 0.5));
  EXPECT_DOUBLE_EQ(trajectory.duration(), 1.5);
  EXPECT_EQ(trajectory.locate(1.2).first, 1U);
}

TEST(PiecewiseBezier, ConcatenatedPlaysBothTrajectoriesBackToBack) {
  CurveSampler sampler(38);
  const PiecewiseBezier first({sampler.curve(3, 1.0), sampler.curve(2, 0.5)});
  const PiecewiseBezier second({sampler.curve(4, 2.0)});
  const PiecewiseBezier both = first.concatenated(second);
  EXPECT_EQ(both.size(), 3U);
  EXPECT_DOUBLE_EQ(both.duration(), 3.5);
  EXPECT_EQ(both.eval(0.7), first.eval(0.7));
  EXPECT_EQ(both.eval(2.5), second.eval(1.0));
  EXPECT_EQ(first.size(), 2U);
}

TEST(PiecewiseBezier, TimeScaledScalesDurationAndDerivatives) {
  CurveSampler sampler(39);
  const PiecewiseBezier trajectory({sampler.curve(5, 1.0), sampler.curve(5, 2.0)});
  const PiecewiseBezier scaled = trajectory.timeScaled(2.0);
  EXPECT_DOUBLE_EQ(scaled.duration(), 6.0);
  for (int s = 0; s <= 10; ++s) {
    const double t = 3.0 * s / 10.0;
    EXPECT_LT((scaled.eval(2.0 * t) - trajectory.eval(t)).norm(), 1e-12);
    EXPECT_LT((scaled.derivative(2.0 * t, 2) - trajectory.derivative(t, 2) / 4.0).norm(), 1e-10);
  }
  EXPECT_THROW((void)trajectory.timeScaled(-1.0), std::invalid_argument);
}

TEST(PiecewiseBezier, TailRebasesRemainingTrajectoryToStartAtZero) {
  CurveSampler sampler(40);
  const PiecewiseBezier trajectory(
      {sampler.curve(5, 1.0), sampler.curve(4, 2.0), sampler.curve(3, 0.5)});
  for (const double cut : {0.3, 1.0, 1.8, 3.2}) {
    const PiecewiseBezier rest = trajectory.tail(cut);
    EXPECT_NEAR(rest.duration(), trajectory.duration() - cut, 1e-12);
    for (int s = 0; s <= 20; ++s) {
      const double t = rest.duration() * s / 20.0;
      EXPECT_LT((rest.eval(t) - trajectory.eval(cut + t)).norm(), 1e-12) << "cut " << cut;
      EXPECT_LT((rest.derivative(t, 1) - trajectory.derivative(cut + t, 1)).norm(), 1e-9);
    }
  }
}

TEST(PiecewiseBezier, TailAtPieceBoundaryKeepsWholePieces) {
  CurveSampler sampler(41);
  const Bezier second = sampler.curve(4, 2.0);
  const PiecewiseBezier trajectory({sampler.curve(5, 1.0), second});
  const PiecewiseBezier rest = trajectory.tail(1.0);
  ASSERT_EQ(rest.size(), 1U);
  EXPECT_EQ(rest.piece(0).controlPoints(), second.controlPoints());
}

TEST(PiecewiseBezier, TailPastEndIsEmptyAndBeforeStartIsWhole) {
  CurveSampler sampler(42);
  const PiecewiseBezier trajectory({sampler.curve(5, 1.0), sampler.curve(4, 2.0)});
  EXPECT_TRUE(trajectory.tail(3.0).empty());
  EXPECT_TRUE(trajectory.tail(10.0).empty());
  EXPECT_EQ(trajectory.tail(-1.0).size(), 2U);
  EXPECT_DOUBLE_EQ(trajectory.tail(0.0).duration(), 3.0);
}

}  // namespace
}  // namespace mrnav::splines
