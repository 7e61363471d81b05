#include "dynamics/kinematic_dynamics.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "dynamics_test_support.hpp"

namespace mrnav::sim {
namespace {

using testing::straight;

TEST(KinematicDynamics, FollowsTheActiveTrajectoryExactly) {
  KinematicDynamics d(Points{Vector3::Zero(), Vector3(0, 5, 0)});
  EXPECT_EQ(d.command(0, straight(Vector3::Zero(), Vector3(3, 0, 0), 3.0, 0.5)), CommandOutcome::kAccepted);
  d.advanceTo(0.4);
  EXPECT_EQ(d.robot(0).position, Vector3::Zero());
  d.advanceTo(2.0);
  EXPECT_NEAR(d.robot(0).position.x(), 1.5, 1e-12);
  EXPECT_NEAR(d.robot(0).velocity.x(), 1.0, 1e-12);
  EXPECT_EQ(d.robot(1).position, Vector3(0, 5, 0));
  EXPECT_EQ(d.counters().activated, 1u);
}

TEST(KinematicDynamics, ActivatesAtOnceWhenTheActivationIsNow) {
  KinematicDynamics d(Points{Vector3::Zero()});
  d.advanceTo(1.0);
  ASSERT_EQ(d.command(0, straight(Vector3::Zero(), Vector3(1, 0, 0), 1.0, 1.0)), CommandOutcome::kAccepted);
  ASSERT_TRUE(d.motion(0).active().has_value());
  EXPECT_EQ(d.counters().activated, 1u);
}

TEST(KinematicDynamics, DiscardsLatePlans) {
  KinematicDynamics d(Points{Vector3::Zero()});
  d.advanceTo(1.0);
  EXPECT_EQ(d.command(0, straight(Vector3::Zero(), Vector3(1, 0, 0), 1.0, 0.99)), CommandOutcome::kLate);
  EXPECT_EQ(d.counters().late, 1u);
  d.advanceTo(3.0);
  EXPECT_EQ(d.robot(0).position, Vector3::Zero());
}

TEST(KinematicDynamics, HoldsTheEndOfTheLastPlan) {
  KinematicDynamics d(Points{Vector3::Zero()});
  d.command(0, straight(Vector3::Zero(), Vector3(1, 0, 0), 1.0, 0.0));
  d.advanceTo(50.0);
  EXPECT_NEAR(d.robot(0).position.x(), 1.0, 1e-12);
  EXPECT_EQ(d.robot(0).velocity, Vector3::Zero());
}

TEST(KinematicDynamics, RejectsAndCountsBadCommands) {
  KinematicDynamics d(Points{Vector3::Zero()});
  EXPECT_EQ(d.command(1, straight(Vector3::Zero(), Vector3(1, 0, 0), 1.0, 0.0)), CommandOutcome::kInvalid);
  EXPECT_EQ(d.command(0, MotorSpeedsCommand{}), CommandOutcome::kWrongKind);
  EXPECT_EQ(d.command(0, splines::TimedTrajectory{}), CommandOutcome::kInvalid);
  EXPECT_EQ(d.counters().invalid, 2u);
  EXPECT_EQ(d.counters().wrong_kind, 1u);
  EXPECT_THROW(d.robot(1), std::out_of_range);
  d.advanceTo(1.0);
  EXPECT_THROW(d.advanceTo(0.5), std::invalid_argument);
}

TEST(KinematicDynamics, SpeedBoundCoversDuePlansAndObstacles) {
  DynamicObstaclesConfig c;
  c.count = 3;
  c.desired_speed = 0.7;
  c.repulsion_strength = 0.0;
  KinematicDynamics d(Points{Vector3::Zero()}, ObstacleSwarm(c, 1, Points{Vector3::Zero()}));
  EXPECT_NEAR(d.speedBound(0.0), 0.7, 1e-9);
  d.command(0, straight(Vector3::Zero(), Vector3(2, 0, 0), 1.0, 0.5));
  EXPECT_NEAR(d.speedBound(0.4), 0.7, 1e-9);
  EXPECT_DOUBLE_EQ(d.speedBound(0.5), 2.0);
}

}  // namespace
}  // namespace mrnav::sim
