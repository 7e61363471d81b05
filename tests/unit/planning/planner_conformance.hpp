#pragma once
/// Planner conformance suite (conventions "Tests", after OMPL's PlannerTest): a typed GoogleTest
/// suite every planning::Planner passes. Instantiate it with a factory type providing
///
///   struct MyFactory {
///     static std::unique_ptr<mrnav::planning::Planner> make(mrnav::planning::RobotTask task);
///   };
///   INSTANTIATE_TYPED_TEST_SUITE_P(My, PlannerConformance, ::testing::Types<MyFactory>);
///
/// in one test source per planner. A factory may also declare
///
///     static constexpr double kSafeHorizonS = ...;
///
/// when the planner guarantees obstacle avoidance only for the first kSafeHorizonS seconds of a
/// plan (the part executed before the next iteration, e.g. eBVC, which ignores obstacles beyond
/// its check distance); by default the whole plan must be collision-free. Scenarios are small 3D
/// worlds with box robots (0.2 m cubes), leaf boxes of a 0.5 m ObstacleMap and straight desired
/// trajectories at the velocity limit.

#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"
#include "splines/piecewise_bezier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

namespace mrnav::planning::testing {

/// Time over which a plan must avoid the other robots' current shapes: one replanning period of
/// the dissertation's experiments (Sec. 4.6), the part executed before the next plan.
inline constexpr double kRobotSafeHorizon = 0.1;
/// Sampling step of the collision and limit checks [s].
inline constexpr double kCheckStep = 0.002;

/// Straight desired trajectory from `from` to `to` travelled at `speed`.
inline splines::PiecewiseBezier straightLine(const Vector3& from, const Vector3& to, double speed) {
  const double duration = std::max((to - from).norm() / speed, 1e-3);
  return splines::PiecewiseBezier({splines::Bezier(Points{from, to}, duration)});
}

/// Task of a 0.2 m cube robot in the Sec. 4.6 workspace with the Sec. 4.6 limits.
inline RobotTask makeTask(const Vector3& from, const Vector3& to, int continuity = 2,
                          std::uint32_t id = 0) {
  RobotTask task;
  task.id = RobotId{id};
  task.continuity = continuity;
  task.max_derivative = {3.67, 4.88};
  task.desired = straightLine(from, to, task.max_derivative.front());
  return task;
}

/// Snapshot of a robot at rest at `position`.
inline Snapshot atRest(const Vector3& position, int continuity, double time = 0.0) {
  Snapshot s;
  s.time = time;
  s.state.assign(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
  s.state[0] = position;
  return s;
}

/// The state of `trajectory` at local time t, derivatives 0..continuity.
inline std::vector<Vector3> stateAt(const splines::PiecewiseBezier& trajectory, double t,
                                    int continuity) {
  std::vector<Vector3> state;
  for (int k = 0; k <= continuity; ++k) {
    state.push_back(trajectory.derivative(t, k));
  }
  return state;
}

/// First sampled time in [from, to] at which the robot shape intersects an obstacle of `map`,
/// or NaN when none does.
inline double firstObstacleHit(const splines::PiecewiseBezier& trajectory,
                               const geometry::AlignedBox& shape, const map::ObstacleMap& map,
                               double from, double to) {
  for (double t = from; t <= to + 1e-12; t += kCheckStep) {
    if (map.anyIntersecting(shape.translated(trajectory.eval(t)))) {
      return t;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Largest sampled |f^(k)(t)| / gamma_k over k and t.
inline double worstLimitRatio(const splines::PiecewiseBezier& trajectory,
                              const std::vector<double>& limits) {
  double worst = 0.0;
  for (double t = 0.0; t <= trajectory.duration() + 1e-12; t += kCheckStep) {
    for (std::size_t k = 1; k <= limits.size(); ++k) {
      worst = std::max(worst, trajectory.derivative(t, static_cast<int>(k)).norm() / limits[k - 1]);
    }
  }
  return worst;
}

template <class Factory, class = void>
struct SafeHorizon {
  static double of(double duration) { return duration; }
};
template <class Factory>
struct SafeHorizon<Factory, std::void_t<decltype(Factory::kSafeHorizonS)>> {
  static double of(double duration) { return std::min(duration, Factory::kSafeHorizonS); }
};

template <class Factory>
class PlannerConformance : public ::testing::Test {
 protected:
  static std::unique_ptr<Planner> make(RobotTask task) { return Factory::make(std::move(task)); }
  /// End of the part of a plan of length `duration` that must be collision-free.
  static double safeUntil(double duration) { return SafeHorizon<Factory>::of(duration); }
};

TYPED_TEST_SUITE_P(PlannerConformance);

TYPED_TEST_P(PlannerConformance, TrivialProblemSucceedsAndMovesTowardGoal) {
  const Vector3 start(0, 0, 1.5);
  const Vector3 goal(6, 0, 1.5);
  auto planner = this->make(makeTask(start, goal));
  const PlanResult r = planner->plan(atRest(start, 2));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  const double t = std::min(1.0, r.trajectory.duration());
  EXPECT_LT((r.trajectory.eval(t) - goal).norm(), (start - goal).norm() - 0.1);
  EXPECT_LT((r.trajectory.eval(r.trajectory.duration()) - goal).norm(), (start - goal).norm());
  EXPECT_GT(r.total_seconds, 0.0);
}

TYPED_TEST_P(PlannerConformance, BlockedGoalReturnsAStatusAndStaysSafe) {
  // The goal sits inside a closed shell of obstacle boxes.
  const Vector3 start(0, 0, 2.0);
  const Vector3 goal(5, 0, 2.0);
  map::ObstacleMap map(0.5);
  const geometry::AlignedBox outer =
      geometry::AlignedBox::fromCenterSize(goal, Vector3::Constant(3.0));
  const geometry::AlignedBox inner =
      geometry::AlignedBox::fromCenterSize(goal, Vector3::Constant(2.0));
  for (double x = outer.min().x(); x < outer.max().x(); x += 0.5) {
    for (double y = outer.min().y(); y < outer.max().y(); y += 0.5) {
      for (double z = outer.min().z(); z < outer.max().z(); z += 0.5) {
        const Vector3 c(x + 0.25, y + 0.25, z + 0.25);
        if (!inner.contains(c)) {
          map.addBox(geometry::AlignedBox(Vector3(x, y, z), Vector3(x + 0.5, y + 0.5, z + 0.5)));
        }
      }
    }
  }
  RobotTask task = makeTask(start, goal);
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.obstacles = &map;
  for (int iteration = 0; iteration < 5; ++iteration) {
    const PlanResult r = planner->plan(s);
    if (!r.ok()) {
      EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
      continue;
    }
    EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                            this->safeUntil(r.trajectory.duration()))));
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TYPED_TEST_P(PlannerConformance, RejectsInvalidSnapshots) {
  auto planner = this->make(makeTask(Vector3(0, 0, 1), Vector3(3, 0, 1)));
  Snapshot wrong_size = atRest(Vector3(0, 0, 1), 1);
  EXPECT_EQ(planner->plan(wrong_size).status, PlanStatus::kInvalidInput);
  Snapshot empty;
  EXPECT_EQ(planner->plan(empty).status, PlanStatus::kInvalidInput);
  Snapshot nan_state = atRest(Vector3(0, 0, 1), 2);
  nan_state.state[1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner->plan(nan_state).status, PlanStatus::kInvalidInput);
  Snapshot inf_position = atRest(Vector3(0, 0, 1), 2);
  inf_position.state[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner->plan(inf_position).status, PlanStatus::kInvalidInput);
}

TYPED_TEST_P(PlannerConformance, MatchesStartStateUpToContinuity) {
  for (int c : {1, 2}) {
    const Vector3 start(0, 0, 2);
    auto planner = this->make(makeTask(start, Vector3(6, 2, 2), c));
    Snapshot s = atRest(start, c);
    s.state[1] = Vector3(1.0, 0.5, -0.2);
    if (c >= 2) {
      s.state[2] = Vector3(0.3, -0.2, 0.1);
    }
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << "c=" << c << " " << toString(r.status) << ": " << r.message;
    for (int k = 0; k <= c; ++k) {
      EXPECT_LT((r.trajectory.derivative(0.0, k) - s.state[static_cast<std::size_t>(k)]).norm(),
                1e-6)
          << "c=" << c << " k=" << k;
    }
  }
}

TYPED_TEST_P(PlannerConformance, TrajectoryIsContinuousUpToDegree) {
  map::ObstacleMap map(0.5);
  map.addBox(geometry::AlignedBox(Vector3(2.0, -0.5, 0.0), Vector3(2.5, 0.5, 5.0)));
  for (int c : {1, 2}) {
    const Vector3 start(0, 0, 2);
    auto planner = this->make(makeTask(start, Vector3(6, 0, 2), c));
    Snapshot s = atRest(start, c);
    s.obstacles = &map;
    s.state[1] = Vector3(0.5, 0.0, 0.0);
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_LT(r.trajectory.continuityError(c), 1e-6) << "c=" << c;
  }
}

TYPED_TEST_P(PlannerConformance, AvoidsObstaclesAndOtherRobots) {
  map::ObstacleMap map(0.5);
  for (const Vector3& c : {Vector3(2.0, 0.0, 0.0), Vector3(3.5, 1.0, 0.0), Vector3(3.5, -1.0, 0.0),
                           Vector3(5.0, 0.0, 0.0)}) {
    map.addBox(geometry::AlignedBox(c + Vector3(-0.5, -0.5, 0.0), c + Vector3(0.5, 0.5, 5.0)));
  }
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(7, 0, 2));
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(1.0, 0.0, 0.0);
  s.obstacles = &map;
  // A robot beside the path, 0.2 m away; head-on at speed it would ask for a stop no planner
  // can make within one replanning period.
  SensedRobot other;
  other.id = RobotId{7};
  other.position = Vector3(0.6, 0.4, 2.0);
  other.shape = geometry::AlignedBox::fromCenterSize(other.position, Vector3::Constant(0.2));
  s.robots.push_back(other);
  for (int iteration = 0; iteration < 5; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                            this->safeUntil(r.trajectory.duration()))));
    for (double t = 0.0; t <= kRobotSafeHorizon; t += kCheckStep) {
      ASSERT_FALSE(task.shape.translated(r.trajectory.eval(t)).intersects(other.shape))
          << "t=" << t;
    }
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TYPED_TEST_P(PlannerConformance, ObeysDynamicLimits) {
  const Vector3 start(-5, -5, 1);
  RobotTask task = makeTask(start, Vector3(8, 6, 3));
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(2.0, 1.0, 0.0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_LE(worstLimitRatio(r.trajectory, task.max_derivative), 1.0 + 1e-6);
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TYPED_TEST_P(PlannerConformance, HonoursStopCondition) {
  const Vector3 start(0, 0, 1);
  auto planner = this->make(makeTask(start, Vector3(10, 0, 1)));
  const PlanResult expired =
      planner->plan(atRest(start, 2), core::StopCondition::after(std::chrono::nanoseconds(0)));
  EXPECT_EQ(expired.status, PlanStatus::kTimeLimit) << expired.message;
  EXPECT_LT(expired.total_seconds, 0.5);
  auto flag = std::make_shared<std::atomic<bool>>(true);
  const PlanResult cancelled =
      planner->plan(atRest(start, 2), core::StopCondition::cancelFlag(flag));
  EXPECT_EQ(cancelled.status, PlanStatus::kTimeLimit) << cancelled.message;
  const PlanResult afterwards = planner->plan(atRest(start, 2));
  EXPECT_TRUE(afterwards.ok()) << afterwards.message;
}

TYPED_TEST_P(PlannerConformance, RepeatedCallsAreSafeAndDeterministic) {
  map::ObstacleMap map(0.5);
  map.addBox(geometry::AlignedBox(Vector3(3.0, -1.0, 0.0), Vector3(4.0, 0.5, 5.0)));
  const Vector3 start(0, 0, 2);
  const Vector3 goal(8, 0, 2);
  RobotTask task = makeTask(start, goal);
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.obstacles = &map;
  const PlanResult a = planner->plan(s);
  const PlanResult b = planner->plan(s);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory.piece(i).controlPoints(), b.trajectory.piece(i).controlPoints());
    EXPECT_EQ(a.trajectory.piece(i).duration(), b.trajectory.piece(i).duration());
  }
  double closest = (start - goal).norm();
  for (int iteration = 0; iteration < 40; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << "iteration " << iteration << ": " << toString(r.status) << ": "
                        << r.message;
    EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0, 0.1)));
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
    closest = std::min(closest, (s.state[0] - goal).norm());
  }
  EXPECT_LT(closest, (start - goal).norm() - 2.0);
}

REGISTER_TYPED_TEST_SUITE_P(PlannerConformance, TrivialProblemSucceedsAndMovesTowardGoal,
                            BlockedGoalReturnsAStatusAndStaysSafe, RejectsInvalidSnapshots,
                            MatchesStartStateUpToContinuity, TrajectoryIsContinuousUpToDegree,
                            AvoidsObstaclesAndOtherRobots, ObeysDynamicLimits, HonoursStopCondition,
                            RepeatedCallsAreSafeAndDeterministic);

}  // namespace mrnav::planning::testing
