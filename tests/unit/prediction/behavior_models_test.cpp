#include "prediction/behavior_models.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace mrnav::prediction {
namespace {

TEST(BehaviorModels, GoalAttractiveMovesTowardsTheGoalAtTheDesiredSpeed) {
  const GoalAttractiveMovement m(Vector3(4, 0, 3), 2.0);
  EXPECT_TRUE(m.desiredVelocity(Vector3(0, 0, 0)).isApprox(Vector3(1.6, 0, 1.2), 1e-12));
  EXPECT_EQ(m.desiredVelocity(Vector3(4, 0, 3)), Vector3::Zero());
}

TEST(BehaviorModels, ConstantVelocityIgnoresThePosition) {
  const ConstantVelocityMovement m(Vector3(1, -2, 0.5));
  EXPECT_EQ(m.desiredVelocity(Vector3(7, 7, 7)), Vector3(1, -2, 0.5));
}

TEST(BehaviorModels, RotatingCirclesTheVerticalAxisCounterClockwise) {
  const RotatingMovement m(Vector3(1, 1, 0), 3.0);
  EXPECT_TRUE(m.desiredVelocity(Vector3(2, 1, 5)).isApprox(Vector3(0, 3, 0), 1e-12));
  EXPECT_TRUE(m.desiredVelocity(Vector3(1, 0, 5)).isApprox(Vector3(3, 0, 0), 1e-12));
  EXPECT_EQ(m.desiredVelocity(Vector3(1, 1, 4)), Vector3::Zero());
}

TEST(BehaviorModels, RepulsionFallsWithTheSquareOfTheDistance) {
  const RepulsiveInteraction r(2.0);
  const Vector3 desired(0.5, 0, 0);
  EXPECT_TRUE(r.velocity(Vector3(0, 0, 1), desired, Vector3::Zero(), Vector3::Zero())
                  .isApprox(Vector3(0.5, 0, 2.0), 1e-12));
  EXPECT_TRUE(r.velocity(Vector3(0, 0, 2), desired, Vector3::Zero(), Vector3::Zero())
                  .isApprox(Vector3(0.5, 0, 0.5), 1e-12));
  EXPECT_EQ(r.velocity(Vector3::Zero(), desired, Vector3::Zero(), Vector3::Zero()), desired);
}

TEST(BehaviorModels, NegativeStrengthAttractsTowardTheRobot) {
  const RepulsiveInteraction r(-0.5);
  EXPECT_TRUE(r.velocity(Vector3(0, 0, 1), Vector3::Zero(), Vector3::Zero(), Vector3::Zero())
                  .isApprox(Vector3(0, 0, -0.5), 1e-12));
  EXPECT_THROW(RepulsiveInteraction(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(BehaviorModels, InteractionIsAveragedOverRobots) {
  const ConstantVelocityMovement m(Vector3::Zero());
  const RepulsiveInteraction r(1.0);
  const Vector3 v = interactWithRobots(m, &r, Vector3::Zero(), Points{Vector3(1, 0, 0), Vector3(0, 2, 0)},
                                       Points{Vector3::Zero(), Vector3::Zero()});
  EXPECT_TRUE(v.isApprox(Vector3(-0.5, -0.125, 0), 1e-12));
  EXPECT_EQ(interactWithRobots(m, nullptr, Vector3::Zero(), Points{Vector3(1, 0, 0)}, Points{Vector3::Zero()}),
            Vector3::Zero());
  EXPECT_THROW((void)interactWithRobots(m, &r, Vector3::Zero(), Points{Vector3(1, 0, 0)}, Points{}),
               std::invalid_argument);
}

TEST(BehaviorModels, RejectsInvalidParameters) {
  EXPECT_THROW(GoalAttractiveMovement(Vector3::Zero(), -1.0), std::invalid_argument);
  EXPECT_THROW(RotatingMovement(Vector3::Zero(), std::nan("")), std::invalid_argument);
  EXPECT_THROW(RepulsiveInteraction(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityMovement(Vector3(std::nan(""), 0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::prediction
