// The stall test the planners share (StallDetector) and AsyncBVC's stall climb
// (BvcConfig::stall_climb, docs/ebvc.md "Stall climb").
#include "planning/bvc/bvc_planner.hpp"
#include "planning/stall_detector.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mrnav::planning::bvc {
namespace {

const Vector3 kGoal(10.0, 0.0, 5.0);

TEST(StallDetector, StalledOnlyOnceTheHistoryCoversTheWindow) {
  StallDetector stall(3.0, 0.1);
  const Vector3 p(0.0, 0.0, 5.0);
  EXPECT_FALSE(stall.update(0.0, p, kGoal));
  EXPECT_FALSE(stall.update(1.0, p, kGoal));
  EXPECT_FALSE(stall.update(2.9, p + Vector3(0.05, 0, 0), kGoal));
  EXPECT_TRUE(stall.update(3.0, p, kGoal));
  EXPECT_TRUE(stall.update(4.0, p + Vector3(0.0, 0.05, 0), kGoal));
}

TEST(StallDetector, MovingOrBeingAtTheGoalIsNotAStall) {
  StallDetector stall(3.0, 0.1);
  for (int k = 0; k <= 10; ++k) {  // 0.05 m per second: 0.15 m over every window
    EXPECT_FALSE(stall.update(k, Vector3(0.05 * k, 0, 5), kGoal)) << k;
  }
  StallDetector at_goal(3.0, 0.1);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_FALSE(at_goal.update(k, kGoal + Vector3(0.05, 0, 0), kGoal)) << k;
  }
}

TEST(StallDetector, TimeGoingBackStartsANewHistory) {
  StallDetector stall(3.0, 0.1);
  const Vector3 p(0.0, 0.0, 5.0);
  for (int k = 0; k <= 4; ++k) {
    stall.update(k, p, kGoal);
  }
  EXPECT_TRUE(stall.update(5.0, p, kGoal));
  EXPECT_FALSE(stall.update(0.0, p, kGoal));  // a new run
  EXPECT_FALSE(stall.update(2.0, p, kGoal));
  EXPECT_TRUE(stall.update(3.0, p, kGoal));
}

RobotTask blockedTask(std::uint32_t id) {
  RobotTask task;
  task.id = RobotId{id};
  task.continuity = 1;
  task.shape = geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.31));
  task.workspace = geometry::AlignedBox(Vector3(-15, -15, 0), Vector3(15, 15, 10));
  task.max_derivative = {3.4642, 8.6603};
  task.desired = splines::PiecewiseBezier(
      {splines::Bezier(Points{Vector3(-10, 0, 5), kGoal}, 10.0)});
  return task;
}

/// A robot at rest at (-0.5, 0, 5) behind a teammate's plane x <= 0 across its way to
/// (10, 0, 5); the plane's normal is horizontal, so it leaves every height free.
Snapshot blockedAt(double time, const Vector3& p) {
  Snapshot s;
  s.time = time;
  s.state = {p, Vector3::Zero()};
  s.teammate_constraints.push_back({RobotId{9}, geometry::Hyperplane(Vector3(1, 0, 0), 0.0)});
  return s;
}

BvcConfig climbConfig(double climb) {
  BvcConfig c;
  c.robot_radius = 0.4;
  c.stall_climb = climb;
  c.stall_window = 2.0;
  c.stall_distance = 0.1;
  return c;
}

/// Plans every 0.5 s from the end state of the last plan's first 0.5 s; returns the final
/// position after `calls` calls and checks every plan keeps the sphere behind the plane.
Vector3 fly(AsyncBvcPlanner& planner, int calls) {
  Vector3 p(-0.5, 0.0, 5.0);
  for (int k = 0; k < calls; ++k) {
    const PlanResult r = planner.plan(blockedAt(0.5 * k, p));
    EXPECT_TRUE(r.ok()) << r.message;
    if (!r.ok()) {
      return p;
    }
    for (int q = 0; q <= 40; ++q) {
      EXPECT_LE(r.trajectory.eval(0.1 * q).x(), -0.4 + 1e-4) << "call " << k << " t " << 0.1 * q;
    }
    p = r.trajectory.eval(0.5);
  }
  return p;
}

TEST(StallClimb, AStalledRobotClimbsOrDescendsByIdParityAndKeepsItsPlanes) {
  AsyncBvcPlanner off(blockedTask(0), climbConfig(0.0));
  const Vector3 still = fly(off, 20);
  EXPECT_NEAR(still.z(), 5.0, 1e-3);  // the text's AsyncBVC: jammed at the plane
  EXPECT_NEAR(still.x(), -0.4, 1e-3);

  AsyncBvcPlanner even(blockedTask(2), climbConfig(1.5));
  const Vector3 up = fly(even, 20);
  EXPECT_GT(up.z(), 6.0);
  EXPECT_LE(up.x(), -0.4 + 1e-4);

  AsyncBvcPlanner odd(blockedTask(3), climbConfig(1.5));
  const Vector3 down = fly(odd, 20);
  EXPECT_LT(down.z(), 4.0);
}

TEST(StallClimb, ConfigIsValidated) {
  core::Violations v;
  BvcConfig c;
  c.stall_climb = -1.0;
  c.stall_window = 0.0;
  c.stall_distance = -0.1;
  c.validate(v, "planner.async_bvc");
  std::string all;
  for (const std::string& item : v.items()) {
    all += item + "\n";
  }
  EXPECT_NE(all.find("planner.async_bvc.stall_climb"), std::string::npos) << all;
  EXPECT_NE(all.find("planner.async_bvc.stall_window"), std::string::npos) << all;
  EXPECT_NE(all.find("planner.async_bvc.stall_distance"), std::string::npos) << all;
}

}  // namespace
}  // namespace mrnav::planning::bvc
