#include "planner_conformance.hpp"
#include "planning/rlss/rlss_planner.hpp"
#include "planning/rlss/temporal_rescaling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <random>

namespace mrnav::planning::rlss {
namespace {

using planning::testing::atRest;
using planning::testing::makeTask;
using planning::testing::stateAt;


TEST(RlssConfig, DefaultsAreTheDissertationValues) {
  const RlssConfig c;
  EXPECT_DOUBLE_EQ(c.planning_horizon, 5.0);
  EXPECT_DOUBLE_EQ(c.safety_distance, 0.2);
  EXPECT_DOUBLE_EQ(c.safety_duration, 0.11);
  EXPECT_DOUBLE_EQ(c.replanning_period, 0.1);
  EXPECT_DOUBLE_EQ(c.search_step, 0.77);
  EXPECT_EQ(c.bezier_degree, 12);
  EXPECT_DOUBLE_EQ(c.obstacle_check_distance, 1.0);
  EXPECT_DOUBLE_EQ(c.robot_check_distance, 2.0);
  EXPECT_EQ(c.energy_weights, (std::vector<double>{2.0, 2.8}));
  EXPECT_EQ(c.endpoint_weights, (std::vector<double>{0.0, 150.0, 240.0, 300.0}));
  EXPECT_DOUBLE_EQ(c.endpointWeight(0), 0.0);
  EXPECT_DOUBLE_EQ(c.endpointWeight(3), 300.0);
  EXPECT_DOUBLE_EQ(c.endpointWeight(9), 300.0);
  EXPECT_DOUBLE_EQ(c.preferred_distance, 0.6);
  EXPECT_DOUBLE_EQ(c.preferred_distance_weight, 0.3);
  EXPECT_TRUE(c.prepend);
  EXPECT_TRUE(c.preferred_distance_cost);
  EXPECT_DOUBLE_EQ(c.min_piece_duration, 0.05);
  // Sec. 4.5 senses teammates' shapes only: no velocities, no identities.
  EXPECT_FALSE(c.velocity_aware_robot_planes);
  EXPECT_EQ(c.preset, RlssPreset::kDefault);
  EXPECT_EQ(c.validity_check, ValidityCheck::kExact);
  EXPECT_NO_THROW(core::validateConfig(c, "rlss"));
}

TEST(RlssConfig, DissertationPresetTurnsEveryAdditionOff) {
  RlssConfig given;
  given.bezier_degree = 9;
  given.prepend = false;
  given.validity_check = ValidityCheck::kSampled;
  EXPECT_EQ(effectiveConfig(given).stop_in_cell_fallback, given.stop_in_cell_fallback);
  given.preset = RlssPreset::kDissertation;
  const RlssConfig c = effectiveConfig(given);
  EXPECT_EQ(c.preset, RlssPreset::kDissertation);
  // Kept: the parameters of Sec. 4.6, the ablation switches and the validity check.
  EXPECT_EQ(c.bezier_degree, 9);
  EXPECT_FALSE(c.prepend);
  EXPECT_EQ(c.validity_check, ValidityCheck::kSampled);
  // Off: every addition.
  EXPECT_EQ(c.goal_time_reference, GoalTimeReference::kClock);
  EXPECT_EQ(c.max_search_expansions, std::numeric_limits<int>::max());
  EXPECT_EQ(c.stuck_search_factor, 1);
  EXPECT_EQ(c.stall_path_hysteresis, 0.0);
  EXPECT_EQ(c.max_segment_length, 0.0);
  EXPECT_EQ(c.min_piece_duration, 0.0);
  EXPECT_EQ(c.preferred_distance_mode, PreferredDistanceMode::kTwoSided);
  EXPECT_FALSE(c.stop_at_desired_end || c.braking_reserve || c.braking_reserve_obstacles ||
               c.velocity_aware_robot_planes || c.velocity_aware_obstacle_planes ||
               c.obstacle_braking_reach || c.obstacle_cover_check || c.rescaling_warm_start ||
               c.retry_keeping_first_piece || c.braking_segment_retry ||
               c.stop_in_cell_fallback || c.soft_stop_fallback);
  EXPECT_EQ(c.first_piece_bound, FirstPieceBound::kOff);
  EXPECT_NO_THROW(core::validateConfig(c, "rlss"));
  RlssPreset parsed{};
  EXPECT_TRUE(parseEnum("dissertation", parsed));
  EXPECT_EQ(parsed, RlssPreset::kDissertation);
  EXPECT_STREQ(toString(RlssPreset::kDefault), "default");
}

TEST(RlssPlanner, DissertationPresetKeepsThePreviousPlanOnFailure) {
  // The nominal plan, timed at gamma_1 from rest with no rescaling allowed, violates gamma_2:
  // the default falls back to a stop in the cell, the preset returns the failure (the caller
  // keeps its previous plan, the text's rule).
  const Vector3 start(0, 0, 2);
  RlssConfig config;
  config.max_rescalings = 0;
  const Snapshot s = atRest(start, 2);
  RlssPlanner ours(makeTask(start, Vector3(6, 0, 2)), config);
  const PlanResult fallback = ours.plan(s);
  ASSERT_TRUE(fallback.ok()) << fallback.message;
  EXPECT_TRUE(fallback.fallback);
  config.preset = RlssPreset::kDissertation;
  RlssPlanner text(makeTask(start, Vector3(6, 0, 2)), config);
  EXPECT_EQ(text.config().preset, RlssPreset::kDissertation);
  EXPECT_FALSE(text.config().stop_in_cell_fallback);
  const PlanResult failed = text.plan(s);
  EXPECT_EQ(failed.status, PlanStatus::kDynamicsViolated) << failed.message;
  EXPECT_FALSE(failed.fallback);
}

TEST(RlssConfig, LoadsYamlStrictlyAndReportsEveryViolation) {
  const auto c = core::loadConfig<RlssConfig>(
      YAML::Load("{search_step: 0.5, prepend: false, endpoint_weights: [0, 1], qp: {backend: "
                 "alglib_dense_ipm}}"),
      "planner.rlss");
  EXPECT_DOUBLE_EQ(c.search_step, 0.5);
  EXPECT_FALSE(c.prepend);
  EXPECT_EQ(c.qp.backend, qp::Backend::kAlglibDenseIpm);
  try {
    (void)core::loadConfig<RlssConfig>(
        YAML::Load("{search_step: -1, safety_duration: 0.05, rescaling_factor: 1.0, "
                   "energy_weights: [1, -2], min_piece_duration: -0.1}"),
        "planner.rlss");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    const std::string text = e.what();
    EXPECT_EQ(e.violations().size(), 5U) << text;
    EXPECT_NE(text.find("planner.rlss.search_step"), std::string::npos);
    EXPECT_NE(text.find("planner.rlss.safety_duration"), std::string::npos);
    EXPECT_NE(text.find("planner.rlss.rescaling_factor"), std::string::npos);
    EXPECT_NE(text.find("planner.rlss.energy_weights[1]"), std::string::npos);
    EXPECT_NE(text.find("planner.rlss.min_piece_duration"), std::string::npos);
  }
  EXPECT_THROW((void)core::loadConfig<RlssConfig>(YAML::Load("{serach_step: 1}")),
               core::ConfigError);
  EXPECT_NE(core::describeConfig(RlssConfig{}).find("obstacle_check_distance"), std::string::npos);
}

TEST(RlssPlanner, RejectsTasksTheConfigCannotServe) {
  RlssConfig low_degree;
  low_degree.bezier_degree = 4;
  EXPECT_THROW(RlssPlanner(makeTask(Vector3(0, 0, 1), Vector3(1, 0, 1), 2), low_degree),
               std::invalid_argument);
  RlssConfig bad;
  bad.search_step = 0.0;
  EXPECT_THROW(RlssPlanner(makeTask(Vector3(0, 0, 1), Vector3(1, 0, 1)), bad), core::ConfigError);
  RobotTask no_limits = makeTask(Vector3(0, 0, 1), Vector3(1, 0, 1));
  no_limits.max_derivative.clear();
  EXPECT_THROW(RlssPlanner(no_limits, RlssConfig{}), std::invalid_argument);
}

TEST(RlssPlanner, ReportsTheFourStagesAndDiagnostics) {
  const Vector3 start(0, 0, 2);
  RlssPlanner planner(makeTask(start, Vector3(6, 0, 2)), RlssConfig{});
  const PlanResult r = planner.plan(atRest(start, 2));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.stages.size(), 4U);
  EXPECT_EQ(r.stages[0].stage, "goal_selection");
  EXPECT_EQ(r.stages[1].stage, "discrete_search");
  EXPECT_EQ(r.stages[2].stage, "optimization");
  EXPECT_EQ(r.stages[3].stage, "rescaling");
  const RlssDiagnostics& d = planner.lastDiagnostics();
  EXPECT_TRUE(d.goal.on_desired);
  EXPECT_EQ(d.search.status, SearchStatus::kReachedGoal);
  // Prepended zero-length first piece of duration s (Alg. 2 lines 4 and 7), possibly rescaled.
  ASSERT_GE(d.path.endpoints.size(), 3U);
  EXPECT_EQ(d.path.endpoints[0], d.path.endpoints[1]);
  EXPECT_DOUBLE_EQ(d.path.durations[0], 0.11);
  EXPECT_EQ(r.trajectory.size(), d.path.durations.size());
  EXPECT_GT(d.qp_variables, 0);
  EXPECT_EQ(d.durations.size(), r.trajectory.size());
}

TEST(RlssPlanner, ALateRobotsGoalIsAHorizonAheadOfItsProgressNotOfTheClock) {
  // d(t) from (-20,0,2) to (20,0,2) at 3.67 m/s (T ~ 10.9 s). At T~ = 8 the robot is still at
  // x = -19: with the progress reference the goal is tau = 5 s of d(t) ahead of it, with the
  // clock reference (the text) it is the end of d(t).
  const Vector3 start(-20, 0, 2);
  const Vector3 goal(20, 0, 2);
  const Vector3 late(-19, 0, 2);
  RlssConfig clock;
  clock.goal_time_reference = GoalTimeReference::kClock;
  RlssPlanner text(makeTask(start, goal), clock);
  (void)text.plan(atRest(late, 2, 8.0));
  EXPECT_DOUBLE_EQ(text.lastDiagnostics().goal.goal_time, text.task().desired.duration());

  RlssConfig progress_config;
  progress_config.goal_time_reference = GoalTimeReference::kProgress;
  RlssPlanner progress(makeTask(start, goal), progress_config);
  const PlanResult r = progress.plan(atRest(late, 2, 8.0));
  ASSERT_TRUE(r.ok()) << r.message;
  const GoalSelectionResult& g = progress.lastDiagnostics().goal;
  EXPECT_TRUE(progress.lastDiagnostics().goal_from_progress);
  EXPECT_NEAR(g.goal_time, 1.0 / 3.67 + 5.0, 0.02);
  EXPECT_NEAR(g.goal.x(), -19.0 + 5.0 * 3.67, 0.1);
  EXPECT_NEAR(g.reach_time, 13.0, 0.02);

  // Default (progress_when_unreached): the text's goal while the search reaches it ...
  RlssPlanner reached(makeTask(start, goal), RlssConfig{});
  ASSERT_TRUE(reached.plan(atRest(late, 2, 8.0)).ok());
  EXPECT_FALSE(reached.lastDiagnostics().goal_from_progress);
  EXPECT_DOUBLE_EQ(reached.lastDiagnostics().goal.goal_time, reached.task().desired.duration());
  // ... and the progress goal when it does not and d(t) up to that goal is open (a wall across
  // the line beyond it, and a budget too small to get around the wall: best effort) ...
  RlssConfig small;
  small.max_search_expansions = 20;
  small.stuck_search_factor = 1;
  const auto planBehind = [&](double wall_x) {
    map::ObstacleMap wall(0.5);
    wall.addBox(geometry::AlignedBox(Vector3(wall_x, -4, 0), Vector3(wall_x + 0.5, 4, 5)));
    RlssPlanner unreached(makeTask(start, goal), small);
    Snapshot s = atRest(late, 2, 8.0);
    s.obstacles = &wall;
    (void)unreached.plan(s);
    return unreached.lastDiagnostics();
  };
  const RlssDiagnostics u = planBehind(5.0);
  EXPECT_TRUE(u.goal_from_progress);
  EXPECT_EQ(u.search.status, SearchStatus::kReachedGoal);  // the search for the nearer goal
  EXPECT_NEAR(u.goal.goal_time, 1.0 / 3.67 + 5.0, 0.02);
  EXPECT_NEAR(u.goal.reach_time, 13.0, 0.02);
  // ... but not when d(t) runs through the wall before that goal: following d(t) is no route
  // there, and the text's goal stays.
  const RlssDiagnostics through = planBehind(-10.0);
  EXPECT_EQ(through.search.status, SearchStatus::kBestEffort);
  EXPECT_FALSE(through.goal_from_progress);
  EXPECT_DOUBLE_EQ(through.goal.goal_time, reached.task().desired.duration());
}

TEST(RlssPlanner, RescalingWarmStartBeginsOneStepBelowTheLastStretch) {
  const Vector3 start(-20, 0, 2);
  const Vector3 goal(20, 0, 2);
  RlssConfig config;
  config.rescaling_warm_start = true;
  RlssPlanner warm(makeTask(start, goal), config);
  RlssConfig text = config;
  text.rescaling_warm_start = false;
  RlssPlanner cold(makeTask(start, goal), text);
  const Snapshot s = atRest(start, 2, 0.0);
  ASSERT_TRUE(warm.plan(s).ok());
  ASSERT_TRUE(cold.plan(s).ok());
  const int k = warm.lastDiagnostics().rescalings;
  ASSERT_GE(k, 2) << "the scenario must need rescaling from rest";
  EXPECT_EQ(warm.lastDiagnostics().warm_rescalings, 0);  // nothing to start from yet
  EXPECT_EQ(cold.lastDiagnostics().rescalings, k);
  // Same snapshot again: the warm planner starts at k - 1 rescalings and ends at k, the same
  // stretch the text's rescaling reaches from Alg. 2's durations.
  const PlanResult r = warm.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(warm.lastDiagnostics().warm_rescalings, k - 1);
  EXPECT_EQ(warm.lastDiagnostics().rescalings, k);
  ASSERT_TRUE(cold.plan(s).ok());
  EXPECT_EQ(cold.lastDiagnostics().warm_rescalings, 0);
  EXPECT_NEAR(r.trajectory.duration(), cold.plan(s).trajectory.duration(), 1e-6);
  // Off in the other rescaling mode.
  config.rescaling_mode = RescalingMode::kAllButFirst;
  RlssPlanner other(makeTask(start, goal), config);
  ASSERT_TRUE(other.plan(s).ok());
  ASSERT_TRUE(other.plan(s).ok());
  EXPECT_EQ(other.lastDiagnostics().warm_rescalings, 0);
}

TEST(RlssPlanner, StallTestNeedsAFullWindowInPlaceAwayFromTheEnd) {
  const Vector3 start(-10, 0, 2);
  const Vector3 goal(10, 0, 2);
  RlssPlanner planner(makeTask(start, goal), RlssConfig{});  // window 3 s, radius 1 m
  const auto stalledAt = [&](const Vector3& p, double t) {
    (void)planner.plan(atRest(p, 2, t));
    return planner.lastDiagnostics().stalled;
  };
  // In place: stalled once the calls cover the 3 s window.
  for (int k = 0; k < 30; ++k) {
    EXPECT_FALSE(stalledAt(start, 0.1 * k)) << "t = " << 0.1 * k;
  }
  EXPECT_TRUE(stalledAt(start, 3.0));
  EXPECT_TRUE(stalledAt(start + Vector3(0, 0.5, 0), 3.1));  // swaying within 1 m
  // Moving on: the old samples are more than 1 m away.
  EXPECT_FALSE(stalledAt(start + Vector3(1.5, 0, 0), 3.2));
  // Time going back (a new run) clears the history.
  EXPECT_FALSE(stalledAt(start, 0.0));
  // At the end of d(t) a robot at rest is not stalled.
  RlssPlanner arrived(makeTask(start, goal), RlssConfig{});
  for (int k = 0; k <= 40; ++k) {
    (void)arrived.plan(atRest(goal, 2, 0.1 * k));
    EXPECT_FALSE(arrived.lastDiagnostics().stalled);
  }
}

TEST(RlssPlanner, AblationSwitchesStillPlanInFreeSpace) {
  const Vector3 start(0, 0, 2);
  for (bool prepend : {true, false}) {
    for (bool preferred : {true, false}) {
      RlssConfig config;
      config.prepend = prepend;
      config.preferred_distance_cost = preferred;
      RlssPlanner planner(makeTask(start, Vector3(6, 1, 2)), config);
      Snapshot s = atRest(start, 2);
      SensedRobot other;
      other.id = RobotId{3};
      other.position = Vector3(-0.6, 0.0, 2.0);
      other.shape = geometry::AlignedBox::fromCenterSize(other.position, Vector3::Constant(0.2));
      s.robots.push_back(other);
      const PlanResult r = planner.plan(s);
      EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
      if (prepend) {
        EXPECT_TRUE(r.ok()) << "preferred=" << preferred << ": " << r.message;
      } else {
        EXPECT_NE(planner.lastDiagnostics().path.endpoints[0],
                  planner.lastDiagnostics().path.endpoints[1]);
      }
    }
  }
}

TEST(RlssPlanner, FallsBackToAStopInsideItsCellWhenTheNominalPlanFails) {
  // No rescaling allowed: the nominal plan, timed at gamma_1 from rest, violates gamma_2.
  const Vector3 start(0, 0, 2);
  RlssConfig config;
  config.max_rescalings = 0;
  config.retry_keeping_first_piece = false;
  RlssConfig without = config;
  without.stop_in_cell_fallback = false;
  const Snapshot s = atRest(start, 2);
  RlssPlanner plain(makeTask(start, Vector3(6, 0, 2)), without);
  const PlanResult failed = plain.plan(s);
  ASSERT_EQ(failed.status, PlanStatus::kDynamicsViolated) << failed.message;
  EXPECT_FALSE(failed.fallback);

  RlssPlanner planner(makeTask(start, Vector3(6, 0, 2)), config);
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.fallback);
  EXPECT_TRUE(planner.lastDiagnostics().fallback);
  EXPECT_NE(r.message.find("stop-in-cell fallback after"), std::string::npos) << r.message;
  EXPECT_EQ(r.stages.back().stage, "fallback");
  ASSERT_EQ(r.trajectory.size(), 2U);
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    EXPECT_LT((r.trajectory.eval(t) - start).norm(), 1e-6) << t;
  }
  EXPECT_LT(r.trajectory.derivative(r.trajectory.duration(), 1).norm(), 1e-9);
}

TEST(RlssPlanner, FirstPieceBoundTurnsAFallbackIntoANominalPlan) {
  // 3 m/s head-on towards a teammate 1.2 m ahead: the text's QP asks piece 1 for more than
  // gamma_2 at every stretch, so without the bound only the stop in the cell is left; with it
  // (the default, `retry`) the call returns a nominal plan within the limits.
  const Vector3 start(0, 0, 2);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(3.0, 0, 0);
  const Vector3 q(1.2, 0.05, 2);
  s.robots.push_back(
      {RobotId{1}, geometry::AlignedBox::fromCenterSize(q, Vector3::Constant(0.2)), q});
  RlssConfig off;
  off.first_piece_bound = FirstPieceBound::kOff;
  RlssPlanner text(makeTask(start, Vector3(8, 0, 2)), off);
  const PlanResult without = text.plan(s);
  ASSERT_TRUE(without.ok()) << without.message;
  EXPECT_TRUE(without.fallback);
  EXPECT_FALSE(text.lastDiagnostics().first_piece_bound);

  const RobotTask task = makeTask(start, Vector3(8, 0, 2));
  RlssPlanner planner(task, RlssConfig{});
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.fallback) << r.message;
  EXPECT_TRUE(planner.lastDiagnostics().first_piece_bound);
  EXPECT_TRUE(checkDynamicLimits(r.trajectory, task.max_derivative).ok);
  const std::vector<Vector3> begin = stateAt(r.trajectory, 0.0, 2);
  for (std::size_t k = 0; k < begin.size(); ++k) {
    EXPECT_LT((begin[k] - s.state[k]).norm(), 1e-6) << "derivative " << k;
  }
  // It still moves towards the goal (the nominal route), not a stop in place.
  EXPECT_GT(r.trajectory.eval(r.trajectory.duration()).x(), 1.0);
}

TEST(RlssPlanner, BrakingSegmentRetryGoesOnAlongTheVelocityBeforeTurning) {
  // 2.5 m/s along -x, 5 cm above the +y face of a wall (y <= -0.5, on the map's 0.5 m grid)
  // whose +x face (x = -0.5) is 0.2 m to the -x side of the robot's shape; the goal lies
  // south-east. The search turns south at p, into a sweep whose wall plane x >= -0.3
  // (buffered) asks the robot to stop its -x motion within 0.1 m (31 m/s^2): only the stop in
  // the cell is left. The braking-segment retry first goes on along -x for the braking distance
  // (1.28 m at 0.5 gamma_2) and plans nominally from there.
  map::ObstacleMap wall(0.5);
  wall.addBox(geometry::AlignedBox(Vector3(-5, -5, 0), Vector3(-0.5, -0.5, 5)));
  const Vector3 start(-0.2, -0.35, 2);
  Snapshot s = atRest(start, 1);
  s.state[1] = Vector3(-2.5, 0, 0);
  s.obstacles = &wall;
  const RobotTask task = makeTask(start, Vector3(1, -4, 2), 1);
  RlssConfig off;  // the text's failure handling
  off.braking_segment_retry = false;
  RlssPlanner text(task, off);
  const PlanResult without = text.plan(s);
  ASSERT_TRUE(without.ok()) << without.message;
  EXPECT_TRUE(without.fallback) << without.message;
  EXPECT_FALSE(text.lastDiagnostics().braking_segment);

  RlssPlanner planner(task, RlssConfig{});  // the default
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.fallback) << r.message;
  const RlssDiagnostics& diag = planner.lastDiagnostics();
  EXPECT_TRUE(diag.braking_segment);
  ASSERT_GE(diag.path.endpoints.size(), 3U);
  EXPECT_LT((diag.path.endpoints[2] - (start - Vector3(2.5 * 2.5 / (2 * 0.5 * 4.88), 0, 0))).norm(),
            1e-9);
  EXPECT_TRUE(checkDynamicLimits(r.trajectory, task.max_derivative).ok);
  EXPECT_EQ(r.stages.back().stage, "braking_retry");
  // It keeps moving along -x at first, above the wall's face, not into it.
  EXPECT_LT(r.trajectory.eval(0.2).x(), -0.5);
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    const Vector3 x = r.trajectory.eval(t);
    EXPECT_FALSE(x.x() < -0.4 && x.y() < -0.4) << "t " << t << ": the shape would touch the wall";
  }
}

TEST(RlssPlanner, RejectsNonFiniteRobotShapesAndFailsWhenStartOverlapsARobot) {
  const Vector3 start(0, 0, 2);
  RlssPlanner planner(makeTask(start, Vector3(6, 0, 2)), RlssConfig{});
  Snapshot s = atRest(start, 2);
  SensedRobot overlapping;
  overlapping.id = RobotId{1};
  overlapping.position = start + Vector3(0.1, 0, 0);
  overlapping.shape =
      geometry::AlignedBox::fromCenterSize(overlapping.position, Vector3::Constant(0.2));
  s.robots.push_back(overlapping);
  const PlanResult r = planner.plan(s);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
  s.time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner.plan(s).status, PlanStatus::kInvalidInput);
}

/// A small synchronous simulation (Sec. 4.6): every robot plans from the same snapshot, then all
/// execute delta-t of their plans (a failed plan keeps the previous trajectory).
struct SwarmRun {
  int iterations{0};
  int failures{0};
  bool collision{false};
  std::vector<double> final_distance;
  std::vector<double> plan_seconds;
};

SwarmRun runSwarm(const std::vector<Vector3>& starts, const std::vector<Vector3>& goals,
                  const map::ObstacleMap* map, int max_iterations, const RlssConfig& config) {
  constexpr int kContinuity = 2;
  const std::size_t n = starts.size();
  std::vector<std::unique_ptr<RlssPlanner>> planners;
  std::vector<splines::PiecewiseBezier> plans(n);
  std::vector<std::vector<Vector3>> states(n);
  std::vector<double> plan_start(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    planners.push_back(std::make_unique<RlssPlanner>(
        makeTask(starts[i], goals[i], kContinuity, static_cast<std::uint32_t>(i)), config));
    states[i] = atRest(starts[i], kContinuity).state;
  }
  const geometry::AlignedBox shape = planners[0]->task().shape;
  SwarmRun run;
  double time = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    bool all_there = true;
    for (std::size_t i = 0; i < n; ++i) {
      all_there = all_there && (states[i][0] - goals[i]).norm() < 0.25;
    }
    if (all_there) {
      break;
    }
    ++run.iterations;
    std::vector<PlanResult> results;
    for (std::size_t i = 0; i < n; ++i) {
      Snapshot s;
      s.time = time;
      s.state = states[i];
      s.obstacles = map;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) {
          s.robots.push_back({RobotId{static_cast<std::uint32_t>(j)},
                              shape.translated(states[j][0]), states[j][0]});
        }
      }
      results.push_back(planners[i]->plan(s));
      run.plan_seconds.push_back(results.back().total_seconds);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (results[i].ok()) {
        plans[i] = results[i].trajectory;
        plan_start[i] = time;
      } else {
        ++run.failures;
      }
    }
    // Execute delta-t, checking collisions on a fine time grid.
    for (int k = 1; k <= 20; ++k) {
      const double t = time + 0.1 * k / 20.0;
      for (std::size_t i = 0; i < n; ++i) {
        const Vector3 pi = plans[i].empty() ? states[i][0] : plans[i].eval(t - plan_start[i]);
        const geometry::AlignedBox bi = shape.translated(pi);
        if (map != nullptr && map->anyIntersecting(bi)) {
          run.collision = true;
        }
        for (std::size_t j = i + 1; j < n; ++j) {
          const Vector3 pj = plans[j].empty() ? states[j][0] : plans[j].eval(t - plan_start[j]);
          if (bi.intersects(shape.translated(pj))) {
            run.collision = true;
          }
        }
      }
    }
    time += 0.1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!plans[i].empty()) {
        states[i] = stateAt(plans[i], time - plan_start[i], kContinuity);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    run.final_distance.push_back((states[i][0] - goals[i]).norm());
  }
  return run;
}

TEST(RlssSmoke, TwoRobotsSwapThroughAForestWithoutCollisions) {
  map::ObstacleMap forest(0.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  for (int tree = 0; tree < 10; ++tree) {
    const Vector3 c(coordinate(rng), coordinate(rng), 0.0);
    forest.addBox(
        geometry::AlignedBox(c + Vector3(-0.25, -0.25, 0.0), c + Vector3(0.25, 0.25, 5.0)));
  }
  const std::vector<Vector3> starts{Vector3(-5, 0.1, 1.5), Vector3(5, -0.1, 1.5)};
  const std::vector<Vector3> goals{starts[1], starts[0]};
  const SwarmRun run = runSwarm(starts, goals, &forest, 120, RlssConfig{});
  EXPECT_FALSE(run.collision);
  for (double d : run.final_distance) {
    EXPECT_LT(d, 0.25);
  }
  EXPECT_LE(run.failures, run.iterations / 10);
  std::vector<double> times = run.plan_seconds;
  std::sort(times.begin(), times.end());
  ::testing::Test::RecordProperty("median_plan_ms", std::to_string(1e3 * times[times.size() / 2]));
  ::testing::Test::RecordProperty("max_plan_ms", std::to_string(1e3 * times.back()));
}

}  // namespace
}  // namespace mrnav::planning::rlss
