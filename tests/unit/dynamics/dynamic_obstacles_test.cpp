#include "dynamics/dynamic_obstacles.hpp"

#include <gtest/gtest.h>

#include "prediction/behavior_models.hpp"

namespace mrnav::sim {
namespace {

DynamicObstaclesConfig constantVelocityOnly() {
  DynamicObstaclesConfig c;
  c.count = 10;
  c.movements = {"constant_velocity"};
  c.repulsion_strength = 0.0;
  c.desired_speed = 1.5;
  return c;
}

TEST(ObstacleSwarm, DrawsShapesAndPositionsInTheirRanges) {
  DynamicObstaclesConfig c;
  c.count = 200;
  const ObstacleSwarm s(c, 4, Points{});
  ASSERT_EQ(s.size(), 200u);
  for (const ObstacleState& o : s.states()) {
    const Vector3 size = o.shape.size();
    EXPECT_TRUE((size.array() >= 1.0).all() && (size.array() <= 4.0).all());
    EXPECT_TRUE((o.position.array() >= Vector3(-12, -12, -2).array()).all());
    EXPECT_TRUE((o.position.array() <= Vector3(12, 12, 6).array()).all());
    EXPECT_LE(o.velocity.norm(), 0.5 + 1e-9);
  }
}

TEST(ObstacleSwarm, ConstantVelocityObstaclesMoveInStraightLines) {
  ObstacleSwarm s(constantVelocityOnly(), 9, Points{});
  const std::vector<ObstacleState> before = s.states();
  s.advanceTo(2.0, Points{}, Points{});
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(before[i].velocity.norm(), 1.5, 1e-9);
    EXPECT_TRUE(s.states()[i].position.isApprox(before[i].position + 2.0 * before[i].velocity, 1e-9));
  }
}

TEST(ObstacleSwarm, RepulsionAveragedOverRobotsPushesAway) {
  DynamicObstaclesConfig c = constantVelocityOnly();
  c.count = 1;
  c.desired_speed = 0.0;
  c.repulsion_strength = 1.0;
  c.spawn = scenario::BoxSpec{Vector3(0, 0, 1), Vector3(0, 0, 1)};
  // One robot 1 m below: repulsion 1 m/s upwards; averaged with a far robot (10 m away in x):
  // (1 + 0.01) / 2 along the two directions.
  const ObstacleSwarm one(c, 1, Points{Vector3(0, 0, 0)});
  EXPECT_TRUE(one.states()[0].velocity.isApprox(Vector3(0, 0, 1), 1e-12));
  const ObstacleSwarm two(c, 1, Points{Vector3(0, 0, 0), Vector3(-10, 0, 1)});
  EXPECT_TRUE(two.states()[0].velocity.isApprox(Vector3(0.005, 0, 0.5), 1e-12));
  // The cap applies near a robot.
  const ObstacleSwarm close(c, 1, Points{Vector3(0, 0, 0.9)});
  EXPECT_NEAR(close.states()[0].velocity.norm(), c.max_speed, 1e-9);
}

TEST(ObstacleSwarm, NegativeStrengthAttractsEveryObstacleAlike) {
  // Table 6.4 exp. 19: f^ = -0.5 with repulsion_strength_max 0 is a fixed strength for every
  // obstacle (no per-obstacle draw in [-0.5, 0]); the obstacle moves toward the robot.
  DynamicObstaclesConfig c = constantVelocityOnly();
  c.count = 3;
  c.desired_speed = 0.0;
  c.repulsion_strength = -0.5;
  c.repulsion_strength_max = 0.0;
  c.spawn = scenario::BoxSpec{Vector3(0, 0, 1), Vector3(0, 0, 1)};
  const ObstacleSwarm s(c, 1, Points{Vector3(0, 0, 0)});
  for (const auto& state : s.states()) {
    EXPECT_TRUE(state.velocity.isApprox(Vector3(0, 0, -0.5), 1e-12));
  }
}

TEST(ObstacleSwarm, ReDecidesWithinTheDecisionPeriod) {
  DynamicObstaclesConfig c;
  c.count = 1;
  c.movements = {"goal_attractive"};
  c.repulsion_strength = 1.0;
  c.spawn = scenario::BoxSpec{Vector3(0, 0, 1), Vector3(0, 0, 1)};
  c.goals = scenario::BoxSpec{Vector3(5, 0, 1), Vector3(5, 0, 1)};
  ObstacleSwarm s(c, 2, Points{Vector3(-20, 0, 1)});  // far robot: nearly pure goal attraction
  const Vector3 v0 = s.states()[0].velocity;
  // A robot appears right above: within 0.5 s the obstacle has re-decided and moves down.
  s.advanceTo(0.5, Points{Vector3(0.25, 0, 2)}, Points{Vector3::Zero()});
  EXPECT_GT(v0.x(), 0.49);
  EXPECT_LT(s.states()[0].velocity.z(), -0.1);
}

TEST(ObstacleSwarm, SameSeedSameObstacles) {
  DynamicObstaclesConfig c;
  c.count = 50;
  ObstacleSwarm a(c, 7, Points{Vector3(0, 0, 2)});
  ObstacleSwarm b(c, 7, Points{Vector3(0, 0, 2)});
  a.advanceTo(3.0, Points{Vector3(0, 0, 2)}, Points{Vector3::Zero()});
  b.advanceTo(3.0, Points{Vector3(0, 0, 2)}, Points{Vector3::Zero()});
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.states()[i].position, b.states()[i].position);
  }
}

TEST(ObstacleSwarm, RejectsInvalidConfig) {
  DynamicObstaclesConfig c;
  c.count = 1;
  c.movements = {"teleporting"};
  EXPECT_THROW(ObstacleSwarm(c, 0, Points{}), core::ConfigError);
}

}  // namespace
}  // namespace mrnav::sim
