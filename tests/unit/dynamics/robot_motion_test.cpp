#include "dynamics/robot_motion.hpp"

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"

namespace mrnav::sim {
namespace {

using testing::straight;

TEST(RobotMotion, RestsAtStartBeforeTheFirstTrajectory) {
  RobotMotion m(Vector3(1, 2, 3));
  EXPECT_EQ(m.derivative(5.0, 0), Vector3(1, 2, 3));
  EXPECT_EQ(m.derivative(5.0, 1), Vector3::Zero());
  EXPECT_DOUBLE_EQ(m.speedBound(), 0.0);
  EXPECT_FALSE(m.active().has_value());
}

TEST(RobotMotion, ActivatesAtTheActivationTimeNotBefore) {
  RobotMotion m(Vector3::Zero());
  m.enqueue(straight(Vector3::Zero(), Vector3(2, 0, 0), 2.0, 1.0));
  EXPECT_FALSE(m.activate(0.99));
  EXPECT_EQ(m.derivative(0.99, 0), Vector3::Zero());
  EXPECT_TRUE(m.activate(1.0));
  EXPECT_NEAR(m.derivative(2.0, 0).x(), 1.0, 1e-12);
  EXPECT_NEAR(m.derivative(2.0, 1).x(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.speedBound(), 1.0);
}

TEST(RobotMotion, HoldsTheEndAtRest) {
  RobotMotion m(Vector3::Zero());
  m.enqueue(straight(Vector3::Zero(), Vector3(2, 0, 0), 2.0, 0.0));
  ASSERT_TRUE(m.activate(0.0));
  EXPECT_NEAR(m.derivative(10.0, 0).x(), 2.0, 1e-12);
  EXPECT_EQ(m.derivative(10.0, 1), Vector3::Zero());
  EXPECT_EQ(m.derivative(10.0, 2), Vector3::Zero());
}

TEST(RobotMotion, NewerPlanSupersedesQueuedOnesAtOrAfterItsActivation) {
  RobotMotion m(Vector3::Zero());
  m.enqueue(straight(Vector3::Zero(), Vector3(1, 0, 0), 1.0, 1.0, 1));
  m.enqueue(straight(Vector3::Zero(), Vector3(0, 1, 0), 1.0, 2.0, 2));
  m.enqueue(straight(Vector3::Zero(), Vector3(0, 0, 1), 1.0, 1.5, 3));  // drops plan 2
  ASSERT_EQ(m.pending().size(), 2u);
  EXPECT_EQ(m.pending()[0].plan_id, 1u);
  EXPECT_EQ(m.pending()[1].plan_id, 3u);
  // Both are due at t = 1.6: the newest due one wins and the older is dropped.
  ASSERT_TRUE(m.activate(1.6));
  EXPECT_EQ(m.active()->plan_id, 3u);
  EXPECT_TRUE(m.pending().empty());
}

TEST(RobotMotion, SpeedBoundIncludesPlansDueBeforeTheHorizon) {
  RobotMotion m(Vector3::Zero());
  m.enqueue(straight(Vector3::Zero(), Vector3(4, 0, 0), 1.0, 1.0));
  EXPECT_DOUBLE_EQ(m.speedBound(0.5), 0.0);
  EXPECT_DOUBLE_EQ(m.speedBound(1.0), 4.0);
}

}  // namespace
}  // namespace mrnav::sim
