// The world's start handshake (docs/deploy.md, "Start-up"): the clock starts only when every
// expected remote endpoint is matched, the teammate topic's readers (the DSHT frames) included.
#include "service_kit/start_check.hpp"

#include "dds/topics.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mrnav::service_kit {
namespace {

StackScenario stack(sim::DynamicsKind dynamics, const std::string& reference = "reference") {
  StackScenario s;
  s.stack.world.dynamics = dynamics;
  s.stack.controller.reference = reference;
  return s;
}

TEST(StartCheck, KinematicWorldWaitsForEveryPlannerAndRecorder) {
  const StartCheck c = teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 1, 0);
  EXPECT_EQ(c.topic, dds::topics::kTeammateShapesStates);
  EXPECT_EQ(c.expected, 9);
  EXPECT_EQ(c.remote, "readers (8 medium_horizon_planner, 1 recorder)");
  EXPECT_FALSE(c.ready());
  EXPECT_FALSE(teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 1, 8).ready());
  EXPECT_TRUE(teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 1, 9).ready());
  EXPECT_TRUE(teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 1, 10).ready());
  EXPECT_EQ(teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 0, 0).expected, 8);
}

TEST(StartCheck, RigidBodyWorldCountsPlannersAndControllers) {
  const StartCheck c = teammateReaders(stack(sim::DynamicsKind::kRigidBody), 8, 1, 16);
  EXPECT_EQ(c.expected, 17);
  EXPECT_EQ(c.remote, "readers (8 medium_horizon_planner, 8 safe_controller, 1 recorder)");
  EXPECT_FALSE(c.ready());
}

TEST(StartCheck, BypassedPlannerLeavesTheControllers) {
  const StartCheck c = teammateReaders(stack(sim::DynamicsKind::kRigidBody, "desired"), 2, 0, 2);
  EXPECT_EQ(c.expected, 2);
  EXPECT_EQ(c.remote, "readers (2 safe_controller, 0 recorder)");
  EXPECT_TRUE(c.ready());
}

TEST(StartCheck, NegativeRecorderCountCountsNone) {
  EXPECT_EQ(teammateReaders(stack(sim::DynamicsKind::kKinematic), 3, -2, 0).expected, 3);
}

// The race of a start check without the teammate readers: the planners' trajectory writers and
// odometry readers are matched, their teammate readers not yet; the t = 0 frame would be lost.
TEST(StartCheck, UnmatchedTeammateReadersKeepTheClockStopped) {
  const std::vector<StartCheck> checks{
      {dds::topics::kReferenceTrajectory, "writers (medium_horizon_planner)", 8, 8},
      {dds::topics::kOdometry, "readers (at least one per robot)", 8, 9},
      teammateReaders(stack(sim::DynamicsKind::kKinematic), 8, 1, 6),
      {dds::topics::kGoals, "readers (recorder)", 1, 1},
  };
  EXPECT_EQ(missingEndpoints(checks),
            std::string(dds::topics::kTeammateShapesStates) + ": 6 of 9 readers (8 medium_horizon_planner, 1 recorder)");
}

TEST(StartCheck, MissingEndpointsListsEveryUnreadyCheckAndNothingWhenReady) {
  std::vector<StartCheck> checks{{"a", "writers (x)", 2, 1}, {"b", "readers (y)", 1, 1}, {"c", "readers (z)", 3, 0}};
  EXPECT_EQ(missingEndpoints(checks), "a: 1 of 2 writers (x); c: 0 of 3 readers (z)");
  checks[0].matched = 2;
  checks[2].matched = 3;
  EXPECT_EQ(missingEndpoints(checks), "");
  EXPECT_EQ(missingEndpoints({}), "");
  EXPECT_TRUE((StartCheck{"d", "readers", 0, 0}.ready()));
}

}  // namespace
}  // namespace mrnav::service_kit
