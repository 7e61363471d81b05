#include "planning/rlss/temporal_rescaling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
const AlignedBox kWorkspace(Vector3(-25, -25, 0), Vector3(25, 25, 5));
const std::vector<double> kLimits{3.67, 4.88};

TEST(RlssDynamicLimits, SamplingMissesAPeakBetweenSamples) {
  // Velocity control points 0, 4, 0 over T = 0.01 s (cubic position): |v| peaks at 2 m/s at
  // t = 0.005 s, between the samples t = 0 and t = T, where it is 0.
  const double T = 0.01;
  const Vector3 v1(4, 0, 0);
  const Points position{Vector3::Zero(), Vector3::Zero(), v1 * T / 3.0, v1 * T / 3.0};
  const splines::PiecewiseBezier spike({splines::Bezier(position, T)});
  ASSERT_NEAR(spike.derivative(0.005, 1).norm(), 2.0, 1e-12);
  EXPECT_FALSE(checkDynamicLimits(spike, {1.0}).ok);
  EXPECT_FALSE(checkDynamicLimits(spike, {1.0}, ValidityCheck::kExact).ok);
  const DynamicLimitCheck sampled = checkDynamicLimits(spike, {1.0}, ValidityCheck::kSampled);
  EXPECT_TRUE(sampled.ok);
  EXPECT_LT(sampled.worst_ratio, 1e-9);
  // A constant 2 m/s violates at every sample.
  const splines::PiecewiseBezier line(
      {splines::Bezier(Points{Vector3::Zero(), Vector3(2, 0, 0)}, 1.0)});
  const DynamicLimitCheck fast = checkDynamicLimits(line, {1.0}, ValidityCheck::kSampled);
  EXPECT_FALSE(fast.ok);
  EXPECT_NEAR(fast.worst_ratio, 2.0, 1e-12);
  ValidityCheck parsed{};
  EXPECT_TRUE(parseEnum("sampled", parsed));
  EXPECT_EQ(parsed, ValidityCheck::kSampled);
}

TEST(RlssDynamicLimits, AreDecidedExactlyBySubdivision) {
  // Velocity 2 m/s along x for 1 s.
  const splines::PiecewiseBezier line(
      {splines::Bezier(Points{Vector3::Zero(), Vector3(2, 0, 0)}, 1.0)});
  DynamicLimitCheck check = checkDynamicLimits(line, {1.0});
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.worst_derivative, 1);
  EXPECT_NEAR(check.worst_ratio, 2.0, 1e-12);
  EXPECT_TRUE(checkDynamicLimits(line, {2.0, 1.0}).ok);
  EXPECT_FALSE(checkDynamicLimits(line.timeScaled(0.5), {3.0, 1.0}).ok);
  // A wiggly control polygon whose hull bound is far above the true maximum: the check follows
  // the curve, not the polygon.
  Points wiggly;
  for (int j = 0; j <= 12; ++j) {
    const bool interior = j >= 2 && j <= 10;
    wiggly.emplace_back(j / 12.0, interior && j % 2 == 1 ? -0.05 : 0.05, 0.0);
  }
  const splines::PiecewiseBezier curve({splines::Bezier(wiggly, 1.0)});
  double sampled = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    sampled = std::max(sampled, curve.derivative(i / 20000.0, 1).norm());
  }
  ASSERT_GT(curve.maxDerivativeNormBound(1), 1.3 * sampled);
  EXPECT_TRUE(checkDynamicLimits(curve, {sampled * 1.001}).ok);
  EXPECT_FALSE(checkDynamicLimits(curve, {sampled * 0.999}).ok);
  const DynamicLimitCheck tight = checkDynamicLimits(curve, {sampled * 1.001});
  EXPECT_LE(tight.worst_ratio, 1.0);
  EXPECT_GE(tight.worst_ratio, 0.99);
}

/// A 6 m straight path whose assigned durations are far too short for the limits.
struct FastPath {
  DiscretePath path;
  OptimizationInput input;
  explicit FastPath(double duration) {
    path.endpoints = {Vector3(0, 0, 2), Vector3(0, 0, 2), Vector3(6, 0, 2)};
    path.durations = {0.11, duration};
    input.path = &path;
    input.state = {Vector3(0, 0, 2), Vector3(1, 0, 0), Vector3::Zero()};
    input.shape = kShape;
    input.workspace = kWorkspace;
  }
};

TEST(RlssTemporalRescaling, StretchesDurationsUntilTheLimitsHold) {
  FastPath f(0.8);
  const RlssConfig config;
  TrajectoryOptimizer opt(config, 2);
  ASSERT_TRUE(opt.setConstraints(f.input).ok());
  const OptimizationResult first = opt.solve(f.path.durations);
  ASSERT_TRUE(first.ok()) << first.message;
  ASSERT_FALSE(checkDynamicLimits(first.trajectory, kLimits).ok);
  const RescalingResult r = rescaleUntilFeasible(opt, first.trajectory, f.path.durations, kLimits,
                                                 config, core::StopCondition());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.rescalings, 0);
  EXPECT_TRUE(r.check.ok);
  // Sec. 4.5.4: every piece is stretched by the same factor per rescaling.
  for (std::size_t i = 0; i < r.durations.size(); ++i) {
    EXPECT_NEAR(r.durations[i],
                f.path.durations[i] * std::pow(config.rescaling_factor, r.rescalings), 1e-12);
  }
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.001) {
    EXPECT_LE(r.trajectory.derivative(t, 1).norm(), kLimits[0] * (1 + 1e-9));
    EXPECT_LE(r.trajectory.derivative(t, 2).norm(), kLimits[1] * (1 + 1e-9));
  }
}

TEST(RlssTemporalRescaling, AllButFirstKeepsTheFirstPiece) {
  for (RescalingMode mode : {RescalingMode::kAllButFirst}) {
    FastPath f(0.8);
    RlssConfig config;
    config.rescaling_mode = mode;
    TrajectoryOptimizer opt(config, 2);
    ASSERT_TRUE(opt.setConstraints(f.input).ok());
    const OptimizationResult first = opt.solve(f.path.durations);
    ASSERT_TRUE(first.ok()) << first.message;
    const DynamicLimitCheck check = checkDynamicLimits(first.trajectory, kLimits);
    ASSERT_EQ(check.piece_violates.size(), 2U);
    const RescalingResult r = rescaleUntilFeasible(opt, first.trajectory, f.path.durations, kLimits,
                                                   config, core::StopCondition());
    ASSERT_GT(r.rescalings, 0) << toString(mode);
    EXPECT_DOUBLE_EQ(r.durations[0], f.path.durations[0]);
    EXPECT_NEAR(r.durations[1],
                f.path.durations[1] * std::pow(config.rescaling_factor, r.rescalings), 1e-12);
  }
  RlssConfig parsed;
  EXPECT_TRUE(parseEnum("all_but_first", parsed.rescaling_mode));
  EXPECT_EQ(parsed.rescaling_mode, RescalingMode::kAllButFirst);
  EXPECT_FALSE(parseEnum("violating_pieces", parsed.rescaling_mode));
  EXPECT_STREQ(toString(RescalingMode::kAllPieces), "all_pieces");
}

/// A robot at p = (0, 0, 2) with the prepended path p, p, p + turn (T1 = s, then at gamma_1) and a
/// teammate at (teammate_x, 0, 2); `derivatives` are the state's derivatives 1..c.
struct TeammateAhead {
  DiscretePath path;
  std::vector<SensedRobot> robots;
  OptimizationInput input;
  TeammateAhead(double teammate_x, const Vector3& turn, const std::vector<Vector3>& derivatives) {
    const Vector3 p(0, 0, 2);
    path.endpoints = {p, p, p + turn};
    path.durations = {0.11, turn.norm() / 3.67};
    const Vector3 q(teammate_x, 0, 2);
    robots.push_back({RobotId{1}, AlignedBox::fromCenterSize(q, Vector3::Constant(0.2)), q});
    input.path = &path;
    input.robots = &robots;
    input.state = {p};
    input.state.insert(input.state.end(), derivatives.begin(), derivatives.end());
    input.shape = kShape;
    input.workspace = kWorkspace;
  }
  TeammateAhead(const TeammateAhead&) = delete;
  TeammateAhead& operator=(const TeammateAhead&) = delete;
};

TEST(RlssTemporalRescaling, RetriesKeepingTheFirstPieceWhenStretchingItCannotWork) {
  // Moving at 2.3 m/s toward a teammate whose cell boundary is 0.45 m ahead, turning onto a path
  // along +y: a stretched first piece would have to stop inside the cell, a short one does not.
  const TeammateAhead w(1.1, Vector3(0, 3, 0), {Vector3(2.3, 0, 0)});
  const DiscretePath& path = w.path;
  const OptimizationInput& in = w.input;
  for (bool retry : {false, true}) {
    RlssConfig config;
    config.retry_keeping_first_piece = retry;
    TrajectoryOptimizer opt(config, 1);
    ASSERT_TRUE(opt.setConstraints(in).ok());
    const OptimizationResult first = opt.solve(path.durations);
    ASSERT_TRUE(first.ok()) << first.message;
    const RescalingResult r = rescaleUntilFeasible(opt, first.trajectory, path.durations, kLimits,
                                                   config, core::StopCondition());
    if (!retry) {
      EXPECT_FALSE(r.ok());
      continue;
    }
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_DOUBLE_EQ(r.durations[0], 0.11);
    EXPECT_GT(r.durations[1], path.durations[1]);
  }
}

TEST(RlssTemporalRescaling, FirstPieceBoundKeepsTheSoftTermsWithinGammaTwo) {
  // 3 m/s towards a teammate whose buffered plane is 0.3 m ahead, turning onto a path along +y:
  // piece 1 can only stay in the cell for T1 = s, and the preferred-distance and braking terms
  // at delta-t ask it for more than gamma_2. Stretching every piece never helps (the text's
  // rescaling spends its budget; the T1 = s retry succeeds after 9 more rescalings). With
  // piece 1's acceleration bounded in the QP those terms are met as far as gamma_2 allows, and a
  // third of the stretch suffices.
  const TeammateAhead w(1.0, Vector3(0.8, 2.0, 0), {Vector3(3.0, 0, 0), Vector3::Zero()});
  const DiscretePath& path = w.path;
  const OptimizationInput& in = w.input;
  RlssConfig config;
  TrajectoryOptimizer opt(config, 2, kLimits[1]);
  ASSERT_TRUE(opt.setConstraints(in).ok());
  const OptimizationResult first = opt.solve(path.durations);
  ASSERT_TRUE(first.ok()) << first.message;
  RlssConfig all_pieces = config;
  all_pieces.retry_keeping_first_piece = false;
  const RescalingResult plain = rescaleUntilFeasible(opt, first.trajectory, path.durations,
                                                     kLimits, all_pieces, core::StopCondition());
  EXPECT_EQ(plain.status, RescalingStatus::kBudgetSpent);
  ASSERT_FALSE(plain.check.piece_violates.empty());
  EXPECT_TRUE(plain.check.piece_violates[0]);
  const RescalingResult text = rescaleUntilFeasible(opt, first.trajectory, path.durations,
                                                    kLimits, config, core::StopCondition());
  ASSERT_TRUE(text.ok()) << text.message;
  const RescalingResult r =
      rescaleWithFirstPieceBound(opt, path.durations, kLimits, config, core::StopCondition());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_DOUBLE_EQ(r.durations[0], path.durations[0]);
  EXPECT_LT(3 * r.rescalings, text.rescalings + 1) << r.rescalings << " vs " << text.rescalings;
  EXPECT_TRUE(checkDynamicLimits(r.trajectory, kLimits).ok);
  // The bisection returns a stretch whose predecessor does not meet the limits: with the budget
  // one short of it, the largest stretches tried are r.rescalings - 1 and the search fails.
  ASSERT_GT(r.rescalings, 0);
  RlssConfig one_short = config;
  one_short.max_rescalings = r.rescalings - 1;
  EXPECT_FALSE(
      rescaleWithFirstPieceBound(opt, path.durations, kLimits, one_short, core::StopCondition())
          .ok());
  double hardest = 0.0;
  for (double t = 0.0; t <= r.durations[0]; t += 0.002) {
    const Vector3 a = r.trajectory.derivative(t, 2);
    EXPECT_LE(a.norm(), kLimits[1] * (1.0 + 1e-9)) << "t = " << t;
    hardest = std::max(hardest, -a.x());
  }
  // It brakes with more than an axis box inside the ball would allow (gamma_2 / sqrt(3)).
  EXPECT_GT(hardest, kLimits[1] / std::sqrt(3.0));
  // The bound is removed again: the next solve is the text's QP.
  const OptimizationResult again = opt.solve(path.durations);
  ASSERT_TRUE(again.ok()) << again.message;
  EXPECT_EQ(again.rows, first.rows);
  // Warm: starting at the stretch found gives the same plan in one solve.
  const RescalingResult warm = rescaleWithFirstPieceBound(opt, path.durations, kLimits, config,
                                                          core::StopCondition(), r.rescalings);
  ASSERT_TRUE(warm.ok()) << warm.message;
  EXPECT_EQ(warm.rescalings, r.rescalings);
  EXPECT_EQ(warm.durations, r.durations);
  // Without an acceleration limit there is nothing to bound.
  EXPECT_EQ(rescaleWithFirstPieceBound(opt, path.durations, {3.67}, config, core::StopCondition())
                .status,
            RescalingStatus::kOptimizationFailed);
  // The config key's values.
  FirstPieceBound mode = FirstPieceBound::kOff;
  EXPECT_TRUE(parseEnum("always", mode));
  EXPECT_EQ(mode, FirstPieceBound::kAlways);
  EXPECT_FALSE(parseEnum("sometimes", mode));
  EXPECT_STREQ(toString(RlssConfig{}.first_piece_bound), "retry");
}

TEST(RlssTemporalRescaling, FailsWhenTheBudgetIsSpent) {
  FastPath f(0.5);
  RlssConfig config;
  config.max_rescalings = 2;
  config.retry_keeping_first_piece = false;
  TrajectoryOptimizer opt(config, 2);
  ASSERT_TRUE(opt.setConstraints(f.input).ok());
  const OptimizationResult first = opt.solve(f.path.durations);
  ASSERT_TRUE(first.ok()) << first.message;
  const RescalingResult r = rescaleUntilFeasible(opt, first.trajectory, f.path.durations, kLimits,
                                                 config, core::StopCondition());
  EXPECT_EQ(r.status, RescalingStatus::kBudgetSpent);
  EXPECT_EQ(r.rescalings, 2);
  EXPECT_FALSE(r.check.ok);
}

TEST(RlssTemporalRescaling, FeasibleInputIsReturnedUnchanged) {
  FastPath f(4.0);
  const RlssConfig config;
  TrajectoryOptimizer opt(config, 2);
  ASSERT_TRUE(opt.setConstraints(f.input).ok());
  const OptimizationResult first = opt.solve(f.path.durations);
  ASSERT_TRUE(first.ok()) << first.message;
  const RescalingResult r = rescaleUntilFeasible(opt, first.trajectory, f.path.durations, kLimits,
                                                 config, core::StopCondition());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.rescalings, 0);
  EXPECT_EQ(r.durations, f.path.durations);
}

}  // namespace
}  // namespace mrnav::planning::rlss
