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

/// d(t) runs along y = 0 to x = 6 (2 m/s), up to y = 2.5 and back along y = 2.5; a wall at
/// y in [1.5, 2] separates the legs.
GoalWorld uTurnAroundAWall() {
  GoalWorld w;
  w.desired = splines::PiecewiseBezier(
      {splines::Bezier(Points{Vector3(0, 0, 1), Vector3(6, 0, 1)}, 3.0),
       splines::Bezier(Points{Vector3(6, 0, 1), Vector3(6, 2.5, 1)}, 1.5),
       splines::Bezier(Points{Vector3(6, 2.5, 1), Vector3(0, 2.5, 1)}, 3.0)});
  w.map.addBox(AlignedBox(Vector3(-1, 1.5, 0), Vector3(5, 2, 3)));
  return w;
}

TEST(RlssGoalSelection, PicksTheHorizonPointWhenItIsFree) {
  GoalWorld w;
  const GoalSelectionResult r = selectGoal(w.input(1.0), RlssConfig{}, w.scratch);
  EXPECT_TRUE(r.on_desired);
  EXPECT_DOUBLE_EQ(r.goal_time, 6.0);
  EXPECT_TRUE(r.goal.isApprox(Vector3(12, 0, 1)));
  EXPECT_EQ(r.evaluations, 1);
}

TEST(RlssGoalSelection, ClockReferenceReachesTheGoalAtItsDesiredTimestamp) {
  GoalWorld w;
  const GoalSelectionResult r = selectGoal(w.input(1.0), RlssConfig{}, w.scratch);
  EXPECT_DOUBLE_EQ(r.reach_time, r.goal_time);
}

TEST(RlssGoalSelection, ProgressReferenceMeasuresTheHorizonFromTheRobotsProgress) {
  GoalWorld w;
  // At T~ = 7 the robot is only at x = 4 (progress t = 2): the goal is tau = 5 s ahead of
  // progress, d(7) = (14, 0, 1), not d(10); it should be reached tau after T~.
  GoalSelectionInput in = w.input(7.0, Vector3(4, 0, 1));
  in.progress_time = 2.0;
  const GoalSelectionResult r = selectGoal(in, RlssConfig{}, w.scratch);
  ASSERT_TRUE(r.on_desired);
  EXPECT_DOUBLE_EQ(r.goal_time, 7.0);
  EXPECT_TRUE(r.goal.isApprox(Vector3(14, 0, 1)));
  EXPECT_DOUBLE_EQ(r.reach_time, 12.0);
  // Progress ahead of the clock is capped at T~: the text's goal.
  in = w.input(1.0, Vector3(8, 0, 1));
  in.progress_time = 4.0;
  const GoalSelectionResult capped = selectGoal(in, RlssConfig{}, w.scratch);
  EXPECT_DOUBLE_EQ(capped.goal_time, 6.0);
  EXPECT_DOUBLE_EQ(capped.reach_time, 6.0);
}

TEST(RlssGoalSelection, TrackProgressFindsTheClosestPointInItsWindowAndNeverGoesBack) {
  GoalWorld w;
  const double step = 0.01;
  std::vector<map::ObstacleBox>& s = w.scratch;
  // Beside x = 6 (t = 3), searched from 0 with a 5 s window.
  EXPECT_NEAR(trackProgress(w.desired, 0.0, 5.0, step, Vector3(6, 1, 1), nullptr, s), 3.0, 1e-9);
  // Beyond the window: the window's end.
  EXPECT_NEAR(trackProgress(w.desired, 0.0, 5.0, step, Vector3(18, 0, 1), nullptr, s), 5.0, 1e-9);
  // Behind the previous progress: progress stays.
  EXPECT_NEAR(trackProgress(w.desired, 4.0, 5.0, step, Vector3(0, 0, 1), nullptr, s), 4.0, 1e-9);
  // Clamped to [0, T].
  EXPECT_NEAR(trackProgress(w.desired, 9.0, 5.0, step, Vector3(30, 0, 1), nullptr, s), 10.0,
              1e-9);
  EXPECT_THROW((void)trackProgress(w.desired, 0.0, 5.0, 0.0, Vector3::Zero(), nullptr, s),
               std::invalid_argument);
  EXPECT_THROW((void)trackProgress(splines::PiecewiseBezier{}, 0.0, 5.0, step, Vector3::Zero(),
                                   nullptr, s),
               std::invalid_argument);
}

TEST(RlssGoalSelection, TrackProgressDoesNotJumpBehindAWall) {
  // A robot at (2, 1.4) is 1.1 m from the return leg (through the wall) and 1.4 m from the
  // first leg (in sight).
  GoalWorld w = uTurnAroundAWall();
  const Vector3 p(2, 1.4, 1);
  const double step = 0.01;
  EXPECT_NEAR(trackProgress(w.desired, 0.0, 10.0, step, p, nullptr, w.scratch), 6.5, 1e-9);
  EXPECT_NEAR(trackProgress(w.desired, 0.0, 10.0, step, p, &w.map, w.scratch), 1.0, 1e-9);
  EXPECT_FALSE(inSight(&w.map, p, Vector3(2, 2.5, 1), w.scratch));
  EXPECT_TRUE(inSight(&w.map, p, Vector3(2, 0, 1), w.scratch));
  EXPECT_TRUE(inSight(nullptr, p, Vector3(2, 2.5, 1), w.scratch));
  // A long segment (several 1 m chunks) along the wall is in sight, one that crosses the wall
  // far from its start is not.
  EXPECT_TRUE(inSight(&w.map, Vector3(-3, 1.0, 1), Vector3(5.5, 1.2, 1), w.scratch));
  EXPECT_FALSE(inSight(&w.map, Vector3(-3, 1.0, 1), Vector3(4, 2.5, 1), w.scratch));
}

TEST(RlssGoalSelection, DesiredStretchFreeFollowsDOfTAroundAWall) {
  // The legs run beside the wall, a straight shortcut through it.
  GoalWorld w = uTurnAroundAWall();
  EXPECT_TRUE(desiredStretchFree(w.desired, 0.0, 7.5, &w.map, w.scratch));
  EXPECT_TRUE(desiredStretchFree(w.desired, 7.5, 0.0, &w.map, w.scratch));    // order-free
  EXPECT_TRUE(desiredStretchFree(w.desired, -3.0, 99.0, &w.map, w.scratch));  // clamped
  const splines::PiecewiseBezier through(
      {splines::Bezier(Points{Vector3(2, 0, 1), Vector3(2, 4, 1)}, 2.0)});
  EXPECT_FALSE(desiredStretchFree(through, 0.0, 2.0, &w.map, w.scratch));
  EXPECT_TRUE(desiredStretchFree(through, 0.0, 0.7, &w.map, w.scratch));  // stops short of it
  EXPECT_TRUE(desiredStretchFree(through, 0.0, 2.0, nullptr, w.scratch));
  EXPECT_THROW((void)desiredStretchFree(splines::PiecewiseBezier(), 0.0, 1.0, &w.map, w.scratch),
               std::invalid_argument);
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
