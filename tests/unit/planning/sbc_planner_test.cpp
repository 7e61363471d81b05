/// The SBC baseline planner (Sec. 6.4.3.3): config, registry entry, and closed-loop flights in
/// which every robot replans every 0.1 s and executes the first 0.1 s of its plan.

#include "planning/sbc/sbc_planner.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/config.hpp"
#include "planner_conformance.hpp"
#include "planning/registry.hpp"

namespace mrnav::planning::sbc {
namespace {

using geometry::AlignedBox;
using testing::atRest;
using testing::makeTask;
using testing::stateAt;

constexpr double kPeriod = 0.1;

/// Smallest bounding-sphere radius of a box (what the barrier keeps apart).
double radiusOf(const AlignedBox& box) { return 0.5 * box.size().norm(); }

RobotTask taskAlong(const Vector3& from, const Vector3& to, double speed, std::uint32_t id = 0) {
  RobotTask task = makeTask(from, to, 2, id);
  task.desired = testing::straightLine(from, to, speed);
  return task;
}

TEST(SbcPlannerConfig, DefaultsValidateAndBadValuesAreRejected) {
  EXPECT_NO_THROW(core::validateConfig(SbcPlannerConfig{}));
  SbcPlannerConfig zero_horizon;
  zero_horizon.horizon = 0.0;
  EXPECT_THROW(core::validateConfig(zero_horizon), core::ConfigError);
  SbcPlannerConfig fine;
  fine.control_step = 1e-6;
  EXPECT_THROW(core::validateConfig(fine), core::ConfigError) << "500000 steps per plan";
  SbcPlannerConfig solver;
  solver.solver = "simplex";
  EXPECT_THROW(core::validateConfig(solver), core::ConfigError);
  SbcPlannerConfig gains;
  gains.velocity_gain = 0.0;
  EXPECT_THROW(core::validateConfig(gains), core::ConfigError);
}

TEST(SbcPlanner, RejectsUnsupportedTasks) {
  RobotTask c0 = makeTask(Vector3(0, 0, 1), Vector3(3, 0, 1), 0);
  EXPECT_THROW(SbcPlanner(c0, SbcPlannerConfig{}), std::invalid_argument);
  RobotTask c3 = makeTask(Vector3(0, 0, 1), Vector3(3, 0, 1), 3);
  EXPECT_THROW(SbcPlanner(c3, SbcPlannerConfig{}), std::invalid_argument);
  RobotTask no_accel = makeTask(Vector3(0, 0, 1), Vector3(3, 0, 1));
  no_accel.max_derivative = {3.0};
  EXPECT_THROW(SbcPlanner(no_accel, SbcPlannerConfig{}), std::invalid_argument);
}

TEST(SbcPlanner, RegistryEntrySensesCurrentObstacleStatesAndTakesThePeriod) {
  const PlannerEntry& e = plannerEntry("sbc");
  EXPECT_EQ(e.label, "SBC");
  EXPECT_EQ(e.dynamic_obstacles, DynamicObstacleInput::kCurrentState);
  EXPECT_TRUE(e.avoids_static_obstacles);
  EXPECT_FALSE(e.dsht_separator.has_value());
  const auto loaded = e.load(YAML::Node(), "planner.sbc", PlannerContext{0.4});
  EXPECT_DOUBLE_EQ(loaded->describe()["replanning_period"].as<double>(), 0.4);
}

TEST(SbcPlanner, PlansCoverTheReplanningPeriod) {
  const Vector3 start(0, 0, 2);
  for (const double period : {0.1, 0.4, 0.5, 1.0, 2.0}) {
    SbcPlannerConfig config;
    config.replanning_period = period;
    SbcPlanner planner(taskAlong(start, Vector3(30, 0, 2), 1.5), config);
    const PlanResult r = planner.plan(atRest(start, 2));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.trajectory.duration(), std::max(0.5, period), 1e-9) << "period " << period;
    EXPECT_EQ(planner.diagnostics().steps,
              static_cast<int>(std::ceil(std::max(0.5, period) / 0.02 - 1e-9)));
    EXPECT_LE(r.trajectory.piece(0).duration(), 0.02 + 1e-12);
  }
}

TEST(SbcPlanner, FollowsTheDesiredTrajectoryWhenFree) {
  const Vector3 start(0, 0, 2);
  const Vector3 goal(8, 0, 2);
  SbcPlanner planner(taskAlong(start, goal, 1.5), SbcPlannerConfig{});
  Snapshot s = atRest(start, 2);
  double worst_lateral = 0.0;
  for (int i = 0; i < 120; ++i) {
    const PlanResult r = planner.plan(s);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_FALSE(r.fallback);
    EXPECT_NEAR(r.trajectory.duration(), 0.5, 1e-9);
    EXPECT_EQ(planner.diagnostics().modified_steps, 0) << "nothing to avoid";
    EXPECT_EQ(planner.diagnostics().steps, 25);
    s.state = stateAt(r.trajectory, kPeriod, 2);
    s.time += kPeriod;
    worst_lateral = std::max(worst_lateral, std::hypot(s.state[0].y(), s.state[0].z() - 2.0));
  }
  EXPECT_LT(worst_lateral, 1e-9);
  EXPECT_LT((s.state[0] - goal).norm(), 0.05) << "12 s for an 8 m line at up to 2 m/s";
  EXPECT_LT(s.state[1].norm(), 0.05);
}

TEST(SbcPlanner, HeadOnTeammatesAvoidEachOther) {
  // Two robots swap places on the same line; both run SBC and see each other only as sensed
  // positions (velocities come from differencing). A tiny offset breaks the symmetry.
  const std::vector<Vector3> starts{Vector3(0, 0, 2), Vector3(8, 0.02, 2)};
  const std::vector<Vector3> goals{Vector3(8, 0, 2), Vector3(0, 0.02, 2)};
  std::vector<std::unique_ptr<SbcPlanner>> planners;
  std::vector<Snapshot> states;
  for (std::size_t i = 0; i < 2; ++i) {
    planners.push_back(std::make_unique<SbcPlanner>(
        taskAlong(starts[i], goals[i], 1.5, static_cast<std::uint32_t>(i)), SbcPlannerConfig{}));
    states.push_back(atRest(starts[i], 2));
  }
  const AlignedBox shape = planners[0]->task().shape;
  const double separation = 2.0 * radiusOf(shape);
  double closest = 1e9;
  int modified = 0;
  for (int it = 0; it < 200; ++it) {
    std::vector<PlanResult> plans;
    for (std::size_t i = 0; i < 2; ++i) {
      Snapshot s = states[i];
      const std::size_t j = 1 - i;
      s.robots.push_back(SensedRobot{RobotId{static_cast<std::uint32_t>(j)},
                                     shape.translated(states[j].state[0]), states[j].state[0]});
      plans.push_back(planners[i]->plan(s));
      ASSERT_TRUE(plans.back().ok()) << plans.back().message;
      modified += planners[i]->diagnostics().modified_steps;
    }
    for (double t = 0.0; t <= kPeriod + 1e-12; t += testing::kCheckStep) {
      closest =
          std::min(closest, (plans[0].trajectory.eval(t) - plans[1].trajectory.eval(t)).norm());
    }
    for (std::size_t i = 0; i < 2; ++i) {
      states[i].state = stateAt(plans[i].trajectory, kPeriod, 2);
      states[i].time += kPeriod;
    }
  }
  EXPECT_GT(modified, 0) << "the barrier must have acted";
  EXPECT_GT(closest, separation) << "bounding spheres overlapped";
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((states[i].state[0] - goals[i]).norm(), 0.25) << "robot " << i << " got past";
  }
}

TEST(SbcPlanner, AvoidsAMovingObstacleComingHeadOn) {
  // A 1 m cube flies at 1 m/s straight at the robot along the robot's desired line.
  const Vector3 start(0, 0, 2);
  const Vector3 goal(10, 0, 2);
  SbcPlanner planner(taskAlong(start, goal, 1.5), SbcPlannerConfig{});
  DynamicObstacle obstacle;
  obstacle.id = 3;
  obstacle.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(1.0));
  obstacle.position = Vector3(9.0, 0.1, 2.0);
  obstacle.velocity = Vector3(-1.0, 0.0, 0.0);
  const double separation = radiusOf(planner.task().shape) + radiusOf(obstacle.shape);
  Snapshot s = atRest(start, 2);
  double closest = 1e9;
  int modified = 0;
  bool nominal_would_hit = false;
  for (int it = 0; it < 150; ++it) {
    s.dynamic_obstacles = {obstacle};
    const PlanResult r = planner.plan(s);
    ASSERT_TRUE(r.ok()) << r.message;
    modified += planner.diagnostics().modified_steps;
    for (double t = 0.0; t <= kPeriod + 1e-12; t += testing::kCheckStep) {
      const Vector3 o = obstacle.position + t * obstacle.velocity;
      closest = std::min(closest, (r.trajectory.eval(t) - o).norm());
      // The obstacle sweeps the robot's desired line, so following it would collide.
      nominal_would_hit = nominal_would_hit || std::abs(o.y()) < separation;
    }
    s.state = stateAt(r.trajectory, kPeriod, 2);
    s.time += kPeriod;
    obstacle.position += kPeriod * obstacle.velocity;
  }
  ASSERT_TRUE(nominal_would_hit);
  EXPECT_GT(modified, 0);
  EXPECT_GT(closest, separation) << "bounding spheres overlapped";
}

TEST(SbcPlanner, BrakesForAMovingObstacleWithinOnePlan) {
  // One plan: robot at 1 m/s towards an obstacle approaching at 1 m/s, 0.9 m between the
  // bounding spheres. The nominal controller would speed up towards it (and close the gap in
  // 0.45 s); the filtered rollout brakes, reverses and keeps the spheres apart over the plan.
  const Vector3 start(0, 0, 2);
  SbcPlanner planner(taskAlong(start, Vector3(10, 0, 2), 2.0), SbcPlannerConfig{});
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(1.0, 0, 0);
  DynamicObstacle obstacle;
  obstacle.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(1.0));
  const double separation = radiusOf(planner.task().shape) + radiusOf(obstacle.shape);
  obstacle.position = Vector3(separation + planner.config().margin + 0.9, 0, 2);
  obstacle.velocity = Vector3(-1.0, 0, 0);
  s.dynamic_obstacles = {obstacle};
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.fallback);
  for (double t = 0.0; t <= r.trajectory.duration() + 1e-12; t += testing::kCheckStep) {
    const Vector3 o = obstacle.position + t * obstacle.velocity;
    ASSERT_GT((r.trajectory.eval(t) - o).norm(), separation) << "t=" << t;
  }
  EXPECT_LT(r.trajectory.derivative(r.trajectory.duration(), 1).x(), 0.0)
      << "it must be backing away by the end of the plan";
  EXPECT_GT(planner.diagnostics().modified_steps, 0);
  EXPECT_EQ(planner.diagnostics().braking_steps, 0) << "the start is inside the safe set";
}

TEST(SbcPlanner, IgnoresStaticObstaclesBelowTheExistenceThreshold) {
  const Vector3 start(0, 0, 2);
  map::ObstacleMap unlikely(0.5);
  unlikely.addBox(AlignedBox(Vector3(0.5, 0.0, 2.0), Vector3(1.0, 0.5, 2.5)), 0.55);
  SbcPlannerConfig config;
  config.existence_threshold = 0.6;
  SbcPlanner planner(taskAlong(start, Vector3(5, 0, 2), 1.5), config);
  Snapshot s = atRest(start, 2);
  s.obstacles = &unlikely;
  ASSERT_TRUE(planner.plan(s).ok());
  EXPECT_EQ(planner.diagnostics().neighbours, 0);
  config.existence_threshold = 0.5;
  SbcPlanner careful(taskAlong(start, Vector3(5, 0, 2), 1.5), config);
  ASSERT_TRUE(careful.plan(s).ok());
  EXPECT_EQ(careful.diagnostics().neighbours, 1) << "a 0.5 m leaf is one sphere";
}

}  // namespace
}  // namespace mrnav::planning::sbc
