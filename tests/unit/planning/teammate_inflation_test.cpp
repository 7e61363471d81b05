#include "planning/teammate_inflation.hpp"

#include <gtest/gtest.h>

namespace mrnav::planning {
namespace {

const geometry::AlignedBox kCube = geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));

TeammateState teammate(std::uint32_t id, double stamp, const Vector3& p, const Vector3& v) {
  return TeammateState{RobotId{id}, stamp, kCube, p, v};
}

TEST(TeammateInflation, GrowsByTheReachOverTheStateAge) {
  InflationConfig config;
  config.planning_lag_s = 0.1;
  config.max_speed = 3.0;
  config.max_acceleration = 2.0;
  // Age 0.5 s, speed 1 m/s: reach min(3, 1 + 2 * 0.5) * 0.5 = 1 m; the gap (9.8 m) is no limit.
  const auto sensed = inflateTeammates({teammate(4, 9.5, Vector3(10, 0, 1), Vector3(1, 0, 0))}, 10.0,
                                       Vector3(0, 0, 1), kCube, config);
  ASSERT_EQ(sensed.size(), 1U);
  EXPECT_EQ(sensed[0].id, RobotId{4});
  EXPECT_EQ(sensed[0].position, Vector3(10, 0, 1));
  EXPECT_NEAR((sensed[0].shape.min() - Vector3(8.9, -1.1, -0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((sensed[0].shape.max() - Vector3(11.1, 1.1, 2.1)).norm(), 0.0, 1e-12);
}

TEST(TeammateInflation, UsesThePlanningLagForFreshStatesAndCapsTheSpeed) {
  InflationConfig config;
  config.planning_lag_s = 0.5;
  config.max_speed = 1.0;
  config.max_acceleration = 10.0;
  const auto sensed = inflateTeammates({teammate(1, 10.0, Vector3(10, 0, 1), Vector3::Zero())}, 10.0,
                                       Vector3(0, 0, 1), kCube, config);
  ASSERT_EQ(sensed.size(), 1U);
  // Horizon 0.5 s at the 1 m/s cap: 0.5 m.
  EXPECT_NEAR(sensed[0].shape.max().x(), 10.6, 1e-12);
}

TEST(TeammateInflation, NeverTakesMoreThanHalfTheGap) {
  InflationConfig config;
  config.planning_lag_s = 1.0;
  const auto sensed = inflateTeammates({teammate(1, 10.0, Vector3(1, 0, 1), Vector3(-2, 0, 0))}, 10.0,
                                       Vector3(0, 0, 1), kCube, config);
  ASSERT_EQ(sensed.size(), 1U);
  // Gap 0.8 m between the cubes: the teammate grows by 0.4 m and the ego keeps the other half.
  EXPECT_NEAR(sensed[0].shape.min().x(), 0.9 - 0.4, 1e-12);
  EXPECT_GE(sensed[0].shape.distance(kCube.translated(Vector3(0, 0, 1))), 0.4 - 1e-12);
}

TEST(TeammateInflation, KeepsSilentTeammatesWithTheWholeHalfGap) {
  InflationConfig config;
  config.teammate_timeout_s = 2.0;
  config.planning_lag_s = 0.0;
  config.max_speed = 2.0;
  // Robot 1 has been silent for 3 s (past the timeout), robot 2 reported 1 s ago, both at rest.
  const auto sensed = inflateTeammates({teammate(1, 7.0, Vector3(5, 0, 1), Vector3::Zero()),
                                        teammate(2, 9.0, Vector3(-5, 0, 1), Vector3::Zero())},
                                       10.0, Vector3(0, 0, 1), kCube, config);
  ASSERT_EQ(sensed.size(), 2U);
  EXPECT_EQ(sensed[0].id, RobotId{1});
  // Gap 4.8 m: the silent teammate takes half of it, the fresh one its reach min(2.0, 4.88 * 1) * 1.
  EXPECT_NEAR(sensed[0].shape.min().x(), 4.9 - 2.4, 1e-12);
  EXPECT_NEAR(sensed[1].shape.max().x(), -4.9 + 2.0 * 1.0, 1e-12);
}

}  // namespace
}  // namespace mrnav::planning
