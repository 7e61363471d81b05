#include "planning/rlss/goal_selection.hpp"

#include <gtest/gtest.h>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;

/// d(t) = (2t, 0, 1) on [0, 10] in a large workspace, robot a 0.2 m cube.
struct GoalWorld {
  splines::PiecewiseBezier desired{
      {splines::Bezier(Points{Vector3(0, 0, 1), Vector3(20, 0, 1)}, 10.0)}};
  std::vector<AlignedBox> robots;
  map::ObstacleMap map{0.5};
  std::vector<map::ObstacleBox> scratch;

  GoalSelectionInput input(double time, const Vector3& position = Vector3(0, 0, 1)) const {
    GoalSelectionInput in;
    in.desired = &desired;
    in.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
    in.workspace = AlignedBox(Vector3(-25, -25, 0), Vector3(25, 25, 5));
    in.robots = &robots;
    in.obstacles = &map;
    in.position = position;
    in.time = time;
    return in;
  }
};

TEST(RlssGoalSelection, PicksTheHorizonPointWhenItIsFree) {
  GoalWorld w;
  const GoalSelectionResult r = selectGoal(w.input(1.0), RlssConfig{}, w.scratch);
  EXPECT_TRUE(r.on_desired);
  EXPECT_DOUBLE_EQ(r.goal_time, 6.0);
  EXPECT_TRUE(r.goal.isApprox(Vector3(12, 0, 1)));
  EXPECT_EQ(r.evaluations, 1);
}

TEST(RlssGoalSelection, ClampsToTheEndOfTheDesiredTrajectory) {
  GoalWorld w;
  const GoalSelectionResult r = selectGoal(w.input(8.0), RlssConfig{}, w.scratch);
  EXPECT_DOUBLE_EQ(r.goal_time, 10.0);
  EXPECT_TRUE(r.goal.isApprox(Vector3(20, 0, 1)));
}

TEST(RlssGoalSelection, MovesToTheClosestTimestampThatKeepsTheSafetyDistance) {
  GoalWorld w;
  // One voxel over x in [11.5, 12]: clear for x <= 11.2 (t <= 5.6) or x >= 12.3 (t >= 6.15).
  w.map.addBox(AlignedBox(Vector3(11.5, -1, 0), Vector3(12.0, 1, 3)));
  const RlssConfig config;
  const double step = config.goal_search_time_step;
  const GoalSelectionResult r = selectGoal(w.input(1.0), config, w.scratch);
  ASSERT_TRUE(r.on_desired);
  EXPECT_NEAR(r.goal_time, 6.15, step + 1e-9);
  EXPECT_GT(r.goal_time, 6.0);
  EXPECT_TRUE(r.goal.isApprox(w.desired.eval(r.goal_time)));
  EXPECT_TRUE(clearOfObjects(w.input(1.0), r.goal, config.safety_distance, w.scratch));
  EXPECT_FALSE(clearOfObjects(w.input(1.0), w.desired.eval(r.goal_time - step),
                              config.safety_distance, w.scratch));
}

TEST(RlssGoalSelection, TreatsRobotsAsObjects) {
  GoalWorld w;
  w.robots.push_back(AlignedBox::fromCenterSize(Vector3(12.0, 0, 1), Vector3::Constant(0.2)));
  const GoalSelectionResult r = selectGoal(w.input(1.0), RlssConfig{}, w.scratch);
  ASSERT_TRUE(r.on_desired);
  // Clear when |x - 12| >= 0.2 + 0.2 = 0.4: t = 6.2, tested before 5.8 (later first on ties).
  EXPECT_NEAR(r.goal_time, 6.2, RlssConfig{}.goal_search_time_step + 1e-9);
  EXPECT_GT(r.goal_time, 6.0);
}

TEST(RlssGoalSelection, KeepsTheSafetyDistanceToTheWorkspaceBoundary) {
  GoalWorld w;
  w.desired = splines::PiecewiseBezier(
      {splines::Bezier(Points{Vector3(0, 0, 4.85), Vector3(20, 0, 4.85)}, 10.0)});
  const GoalSelectionResult r =
      selectGoal(w.input(1.0, Vector3(0, 0, 4.85)), RlssConfig{}, w.scratch);
  EXPECT_FALSE(r.on_desired);
  RlssConfig no_distance;
  no_distance.safety_distance = 0.0;
  EXPECT_TRUE(selectGoal(w.input(1.0), no_distance, w.scratch).on_desired);
}

TEST(RlssGoalSelection, ReturnsTheCurrentPositionWhenNoPointIsSafe) {
  GoalWorld w;
  w.map.addBox(AlignedBox(Vector3(-1, -1, 0), Vector3(21, 1, 2)));
  const Vector3 p(3, 4, 1);
  const GoalSelectionResult r = selectGoal(w.input(2.5, p), RlssConfig{}, w.scratch);
  EXPECT_FALSE(r.on_desired);
  EXPECT_EQ(r.goal, p);
  EXPECT_DOUBLE_EQ(r.goal_time, 2.5);
  // Every timestamp of [0, 10] was tried once (steps of 0.01 s plus both ends).
  EXPECT_GE(r.evaluations, 1000);
  EXPECT_LE(r.evaluations, 1002);
}

TEST(RlssGoalSelection, PlanarWorkspaceAxesAreNotObstacles) {
  GoalWorld w;
  GoalSelectionInput in = w.input(1.0);
  in.workspace = AlignedBox(Vector3(-25, -25, 0.9), Vector3(25, 25, 1.1));
  EXPECT_TRUE(selectGoal(in, RlssConfig{}, w.scratch).on_desired);
}

TEST(RlssGoalSelection, RejectsAMissingDesiredTrajectory) {
  GoalWorld w;
  GoalSelectionInput in = w.input(0.0);
  in.desired = nullptr;
  EXPECT_THROW((void)selectGoal(in, RlssConfig{}, w.scratch), std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::planning::rlss
