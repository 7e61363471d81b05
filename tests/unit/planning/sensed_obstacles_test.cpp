#include "planning/sensed_obstacles.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "prediction/behavior_models.hpp"

namespace mrnav::planning {
namespace {

const geometry::AlignedBox kBox = geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3(1.0, 2.0, 3.0));

std::vector<SensedObstacleState> twoObstacles() {
  return {SensedObstacleState{3, kBox, Vector3(1, 2, 3), Vector3(0.5, 0, 0)},
          SensedObstacleState{7, kBox, Vector3(-4, 0, 1), Vector3(0, -1, 0)}};
}

std::vector<BehaviorHypothesis> oneHypothesis(const Vector3& velocity) {
  return {BehaviorHypothesis{std::make_shared<prediction::ConstantVelocityMovement>(velocity), nullptr, 1.0}};
}

TEST(SensedObstacles, PredictedCarriesTheLookedUpHypothesesPerObstacle) {
  Snapshot snapshot;
  int calls = 0;
  addSensedObstacles(DynamicObstacleInput::kPredicted, twoObstacles(),
                     [&calls](std::uint32_t id) -> std::vector<BehaviorHypothesis> {
                       ++calls;
                       return id == 3 ? oneHypothesis(Vector3(0.5, 0, 0)) : std::vector<BehaviorHypothesis>{};
                     },
                     snapshot);
  EXPECT_EQ(calls, 2);
  EXPECT_TRUE(snapshot.robots.empty());
  ASSERT_EQ(snapshot.dynamic_obstacles.size(), 2U);
  const DynamicObstacle& a = snapshot.dynamic_obstacles[0];
  EXPECT_EQ(a.id, 3U);
  EXPECT_EQ(a.position, Vector3(1, 2, 3));
  EXPECT_EQ(a.velocity, Vector3(0.5, 0, 0));
  EXPECT_EQ(a.shape.min(), kBox.min());  // R0 stays at the origin
  ASSERT_EQ(a.behaviors.size(), 1U);
  EXPECT_EQ(a.behaviors[0].movement->desiredVelocity(Vector3::Zero()), Vector3(0.5, 0, 0));
  // An obstacle without a (fresh) prediction is still sensed, with no hypothesis.
  EXPECT_EQ(snapshot.dynamic_obstacles[1].id, 7U);
  EXPECT_TRUE(snapshot.dynamic_obstacles[1].behaviors.empty());
}

TEST(SensedObstacles, CurrentStateNeverAsksForHypotheses) {
  Snapshot snapshot;
  addSensedObstacles(DynamicObstacleInput::kCurrentState, twoObstacles(),
                     [](std::uint32_t) -> std::vector<BehaviorHypothesis> {
                       ADD_FAILURE() << "kCurrentState looked up a prediction";
                       return {};
                     },
                     snapshot);
  ASSERT_EQ(snapshot.dynamic_obstacles.size(), 2U);
  EXPECT_TRUE(snapshot.dynamic_obstacles[0].behaviors.empty());
  EXPECT_EQ(snapshot.dynamic_obstacles[1].velocity, Vector3(0, -1, 0));
}

TEST(SensedObstacles, AsRobotsAppendsOccupiedBoxesWithOffsetIds) {
  Snapshot snapshot;
  snapshot.robots.push_back(SensedRobot{RobotId{1}, kBox, Vector3::Zero()});
  addSensedObstacles(DynamicObstacleInput::kAsRobots, twoObstacles(), BehaviorLookup(), snapshot);
  EXPECT_TRUE(snapshot.dynamic_obstacles.empty());
  ASSERT_EQ(snapshot.robots.size(), 3U);
  EXPECT_EQ(snapshot.robots[1].id, RobotId{kDynamicObstacleRobotIdBase + 3});
  EXPECT_EQ(snapshot.robots[2].id, RobotId{kDynamicObstacleRobotIdBase + 7});
  EXPECT_EQ(snapshot.robots[2].position, Vector3(-4, 0, 1));
  EXPECT_NEAR((snapshot.robots[2].shape.min() - Vector3(-4.5, -1, -0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((snapshot.robots[2].shape.max() - Vector3(-3.5, 1, 2.5)).norm(), 0.0, 1e-12);
}

TEST(SensedObstacles, PredictedWithoutLookupGivesNoHypotheses) {
  Snapshot snapshot;
  addSensedObstacles(DynamicObstacleInput::kPredicted, twoObstacles(), BehaviorLookup(), snapshot);
  ASSERT_EQ(snapshot.dynamic_obstacles.size(), 2U);
  EXPECT_TRUE(snapshot.dynamic_obstacles[0].behaviors.empty());
}

}  // namespace
}  // namespace mrnav::planning
