#include "metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "map/obstacle_map.hpp"

namespace mrnav::metrics {
namespace {

using geometry::AlignedBox;

/// Piecewise-linear executed trajectory through (time, position) waypoints starting at t = 0.
splines::PiecewiseBezier timed(const std::vector<std::pair<double, Vector3>>& waypoints) {
  std::vector<splines::Bezier> pieces;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double dt = waypoints[i].first - waypoints[i - 1].first;
    if (waypoints[i].second == waypoints[i - 1].second) {
      pieces.emplace_back(Points{waypoints[i].second}, dt);
    } else {
      pieces.emplace_back(Points{waypoints[i - 1].second, waypoints[i].second}, dt);
    }
  }
  return splines::PiecewiseBezier(std::move(pieces));
}

RobotBody body(const Vector3& goal) {
  return RobotBody{AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2)), goal};
}

scenario::MetricsConfig defaults() { return scenario::MetricsConfig{}; }

TEST(Metrics, CollisionDurationOfRobotsCrossingHeadOn) {
  // Closing speed 2 m/s, 0.2 m cubes: they overlap while |dx| < 0.2 m, i.e. for 0.2 s.
  const auto a = timed({{0.0, Vector3(-3, 0, 1)}, {6.0, Vector3(3, 0, 1)}});
  const auto b = timed({{0.0, Vector3(3, 0, 1)}, {6.0, Vector3(-3, 0, 1)}});
  const auto out = evaluateTrajectories({a, b}, {body(Vector3(3, 0, 1)), body(Vector3(-3, 0, 1))},
                                        nullptr, defaults(), 0.001, 8.0);
  for (const RobotOutcome& o : out) {
    EXPECT_TRUE(o.collided);
    EXPECT_TRUE(o.teammate_collision);
    EXPECT_FALSE(o.static_collision);
    EXPECT_NEAR(o.collision_duration_s, 0.2, 0.0011);
    EXPECT_NEAR(o.teammate_collision_duration_s, 0.2, 0.0011);
    EXPECT_TRUE(o.reached_goal);
    EXPECT_FALSE(o.success) << "a colliding robot is not a success";
  }
}

TEST(Metrics, StaticCollisionsUseTheTrueShapes) {
  map::ObstacleMap m(0.5);
  m.addBox(AlignedBox(Vector3(-0.5, -0.5, 0.0), Vector3(0.5, 0.5, 3.0)));
  // Passing through at 1 m/s: overlap while |x| < 0.6 m -> 1.2 s.
  const auto through = timed({{0.0, Vector3(-3, 0, 1)}, {6.0, Vector3(3, 0, 1)}});
  // Grazing the face y = 0.5 exactly: touching is not a collision.
  const auto grazing = timed({{0.0, Vector3(-3, 0.6, 1)}, {6.0, Vector3(3, 0.6, 1)}});
  const auto out =
      evaluateTrajectories({through, grazing}, {body(Vector3(3, 0, 1)), body(Vector3(3, 0.6, 1))},
                           &m, defaults(), 0.001, 7.0);
  EXPECT_TRUE(out[0].static_collision);
  EXPECT_NEAR(out[0].static_collision_duration_s, 1.2, 0.0011);
  EXPECT_FALSE(out[0].teammate_collision);
  EXPECT_FALSE(out[1].collided);
  EXPECT_TRUE(out[1].success);
}

TEST(Metrics, TouchingTeammatesDoNotCollide) {
  const auto a = timed({{0.0, Vector3(0, 0, 1)}, {2.0, Vector3(0, 0, 1)}});
  const auto b = timed({{0.0, Vector3(0.2, 0, 1)}, {2.0, Vector3(0.2, 0, 1)}});
  const auto out = evaluateTrajectories({a, b}, {body(Vector3(0, 0, 1)), body(Vector3(0.2, 0, 1))},
                                        nullptr, defaults(), 0.01, 2.0);
  EXPECT_FALSE(out[0].collided);
  EXPECT_FALSE(out[1].collided);
}

TEST(Metrics, SuccessAndNavigationDurationAtFirstEntryIntoTheGoalRegion) {
  // 5 m at 1 m/s: within 0.25 m of the goal from t = 4.75 s on.
  const auto a = timed({{0.0, Vector3(0, 0, 1)}, {5.0, Vector3(5, 0, 1)}, {8.0, Vector3(5, 0, 1)}});
  const auto out =
      evaluateTrajectories({a}, {body(Vector3(5, 0, 1))}, nullptr, defaults(), 0.001, 8.0);
  EXPECT_TRUE(out[0].reached_goal);
  EXPECT_TRUE(out[0].success);
  EXPECT_FALSE(out[0].deadlocked);
  EXPECT_NEAR(out[0].navigation_duration_s, 4.75, 0.0011);
  EXPECT_NEAR(out[0].path_length_m, 5.0, 1e-9);
}

TEST(Metrics, LeavingTheGoalResetsTheArrivalTime) {
  const auto a = timed({{0.0, Vector3(0, 0, 1)},
                        {2.0, Vector3(2, 0, 1)},
                        {3.0, Vector3(3, 0, 1)},
                        {4.0, Vector3(2, 0, 1)},
                        {6.0, Vector3(2, 0, 1)}});
  const auto out =
      evaluateTrajectories({a}, {body(Vector3(2, 0, 1))}, nullptr, defaults(), 0.001, 6.0);
  EXPECT_TRUE(out[0].reached_goal);
  EXPECT_NEAR(out[0].navigation_duration_s, 3.75, 0.0011);
}

TEST(Metrics, StoppingShortIsAStalledDeadlock) {
  const auto a = timed({{0.0, Vector3(0, 0, 1)}, {3.0, Vector3(3, 0, 1)}, {6.0, Vector3(3, 0, 1)}});
  const auto out =
      evaluateTrajectories({a}, {body(Vector3(4, 0, 1))}, nullptr, defaults(), 0.01, 6.0);
  EXPECT_FALSE(out[0].reached_goal);
  EXPECT_TRUE(out[0].deadlocked);
  EXPECT_TRUE(out[0].stalled);
  EXPECT_FALSE(out[0].success);
  EXPECT_TRUE(std::isnan(out[0].navigation_duration_s));
}

TEST(Metrics, StillMovingAwayFromTheGoalIsADeadlockButNotAStall) {
  const auto a = timed({{0.0, Vector3(0, 0, 1)},
                        {1.0, Vector3(1, 0, 1)},
                        {2.0, Vector3(0, 0, 1)},
                        {3.0, Vector3(1, 0, 1)}});
  const auto out =
      evaluateTrajectories({a}, {body(Vector3(4, 0, 1))}, nullptr, defaults(), 0.01, 3.0);
  EXPECT_TRUE(out[0].deadlocked);
  EXPECT_FALSE(out[0].stalled);
}

TEST(Metrics, CreepingLessThanTheStallDistanceIsStalled) {
  scenario::MetricsConfig config;
  config.deadlock_window = 1.0;
  config.deadlock_distance = 0.01;
  // 5 mm in the last second: stalled; 5 cm: not.
  const auto slow = timed({{0.0, Vector3(0, 0, 1)}, {2.0, Vector3(0.01, 0, 1)}});
  const auto fast = timed({{0.0, Vector3(0, 0, 1)}, {2.0, Vector3(0.1, 0, 1)}});
  const auto out = evaluateTrajectories(
      {slow, fast}, {body(Vector3(4, 0, 1)), body(Vector3(4, 1, 1))}, nullptr, config, 0.01, 2.0);
  EXPECT_TRUE(out[0].stalled);
  EXPECT_FALSE(out[1].stalled);
}

TEST(MetricsRecorder, SettlesWhenEveryRobotIsAtItsGoalOrStalled) {
  MetricsRecorder recorder({body(Vector3(0, 0, 1)), body(Vector3(5, 0, 1))}, nullptr, defaults());
  recorder.record(0.0, Points{Vector3(0, 0, 1), Vector3(1, 0, 1)});
  EXPECT_TRUE(recorder.atGoal(0));
  EXPECT_FALSE(recorder.settled()) << "a run shorter than the stall window cannot settle";
  recorder.record(0.5, Points{Vector3(0, 0, 1), Vector3(1, 0, 1)});
  EXPECT_FALSE(recorder.settled());
  recorder.record(1.0, Points{Vector3(0, 0, 1), Vector3(1, 0, 1)});
  EXPECT_TRUE(recorder.stalled(1));
  EXPECT_TRUE(recorder.settled());
  EXPECT_FALSE(recorder.allAtGoal());
  recorder.record(1.5, Points{Vector3(0, 0, 1), Vector3(1.5, 0, 1)});
  EXPECT_FALSE(recorder.stalled(1));
  EXPECT_THROW(recorder.record(1.5, Points{Vector3(0, 0, 1), Vector3(1.5, 0, 1)}),
               std::invalid_argument);
  EXPECT_THROW(recorder.record(2.0, Points{Vector3(0, 0, 1)}), std::invalid_argument);
}

TEST(RunMetrics, TableColumnsFollowTheDissertation) {
  std::vector<RobotOutcome> robots(5);
  // 0: success in 10 s. 1: reached but collided for 0.4 s in 12 s. 2: deadlocked and collided for 1
  // s. 3: deadlocked, no collision. 4: success in 20 s.
  robots[0].reached_goal = true;
  robots[0].success = true;
  robots[0].navigation_duration_s = 10.0;
  robots[1].reached_goal = true;
  robots[1].collided = robots[1].teammate_collision = true;
  robots[1].collision_duration_s = 0.4;
  robots[1].navigation_duration_s = 12.0;
  robots[2].deadlocked = robots[2].stalled = true;
  robots[2].collided = robots[2].static_collision = true;
  robots[2].collision_duration_s = 1.0;
  robots[3].deadlocked = true;
  robots[4].reached_goal = true;
  robots[4].success = true;
  robots[4].navigation_duration_s = 20.0;
  for (auto& r : robots) {
    r.planning_iterations = 10;
  }
  robots[2].planning_failures = 3;
  const RunMetrics m = computeRunMetrics(robots);
  EXPECT_EQ(m.robots, 5U);
  EXPECT_EQ(m.reached, 3U);
  EXPECT_EQ(m.successes, 2U);
  EXPECT_EQ(m.deadlocked, 2U);
  EXPECT_EQ(m.stalled, 1U);
  EXPECT_EQ(m.colliding, 2U);
  EXPECT_EQ(m.colliding_not_deadlocked, 1U)
      << "Table 4.3 counts colliding robots among the non-deadlocked";
  EXPECT_EQ(m.static_colliding, 1U);
  EXPECT_EQ(m.teammate_colliding, 1U);
  EXPECT_DOUBLE_EQ(m.avg_collision_duration_s, 0.7);
  EXPECT_DOUBLE_EQ(m.avg_collision_duration_not_deadlocked_s, 0.4);
  EXPECT_DOUBLE_EQ(m.avg_navigation_duration_s, 15.0) << "Sec. 6.4.1.3: successful robots only";
  EXPECT_DOUBLE_EQ(m.avg_navigation_duration_reached_s, 14.0) << "Table 4.3: non-deadlocked robots";
  EXPECT_DOUBLE_EQ(m.makespan_s, 20.0);
  EXPECT_EQ(m.planning_iterations, 50U);
  EXPECT_EQ(m.planning_failures, 3U);
}

TEST(RunMetrics, UndefinedAveragesAreNotAvailable) {
  std::vector<RobotOutcome> robots(2);
  robots[0].deadlocked = robots[1].deadlocked = true;
  const RunMetrics m = computeRunMetrics(robots);
  EXPECT_TRUE(std::isnan(m.avg_collision_duration_s));
  EXPECT_TRUE(std::isnan(m.avg_navigation_duration_s));
  EXPECT_TRUE(std::isnan(m.makespan_s));
}

}  // namespace
}  // namespace mrnav::metrics
