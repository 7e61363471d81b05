#include "planning/plan_history.hpp"

#include <gtest/gtest.h>

#include "planning/timed_trajectory.hpp"

namespace mrnav::planning {
namespace {

/// A straight line from `from` to `to` over `duration`, active from `activation`.
TimedTrajectory line(const Vector3& from, const Vector3& to, double duration, double activation,
                     std::uint64_t id) {
  TimedTrajectory t;
  t.activation_s = activation;
  t.plan_id = id;
  t.trajectory = splines::PiecewiseBezier({splines::Bezier(Points{from, to}, duration)});
  t.speed_bound = (to - from).norm() / duration;
  return t;
}

TEST(TimedTrajectory, PlaysBackFromActivationAndHoldsTheEndAtRest) {
  const TimedTrajectory t = line(Vector3(0, 0, 1), Vector3(2, 0, 1), 2.0, 10.0, 1);
  EXPECT_EQ(playback(t, 9.0, 0), Vector3(0, 0, 1));
  EXPECT_EQ(playback(t, 9.0, 1), Vector3::Zero());
  EXPECT_NEAR((playback(t, 11.0, 0) - Vector3(1, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((playback(t, 11.0, 1) - Vector3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(playback(t, 20.0, 0), Vector3(2, 0, 1));
  EXPECT_EQ(playback(t, 20.0, 1), Vector3::Zero());
}

TEST(PlanHistory, ProjectsOpenLoopAlongThePlanInEffectWhenTheVehicleFollowsIt) {
  PlanHistory history;
  history.add(line(Vector3(0, 0, 1), Vector3(4, 0, 1), 4.0, 0.0, 1));
  // The vehicle is where the plan says at t = 1, so the state at t = 1.5 is read off the plan.
  const ProjectedState p = history.project({1.0, Vector3(1, 0, 1), Vector3(1, 0, 0)}, 1.5, 1, 0.05);
  EXPECT_EQ(p.projection, Projection::kOpenLoop);
  ASSERT_EQ(p.state.size(), 2U);
  EXPECT_NEAR((p.state[0] - Vector3(1.5, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p.state[1] - Vector3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.previous.duration(), 2.5, 1e-12);
}

TEST(PlanHistory, UsesTheNewestPlanActiveAtTheActivationTime) {
  PlanHistory history;
  history.add(line(Vector3(0, 0, 1), Vector3(4, 0, 1), 4.0, 0.0, 1));
  history.add(line(Vector3(1, 0, 1), Vector3(1, 3, 1), 3.0, 1.0, 2));
  const ProjectedState p = history.project({0.5, Vector3(0.5, 0, 1), Vector3(1, 0, 0)}, 2.0, 0, 0.05);
  EXPECT_EQ(p.projection, Projection::kOpenLoop);
  EXPECT_NEAR((p.state[0] - Vector3(1, 1, 1)).norm(), 0.0, 1e-12);
}

TEST(PlanHistory, ForgetsNewerPlansTheVehicleDidNotTake) {
  PlanHistory history;
  history.add(line(Vector3(0, 0, 1), Vector3(4, 0, 1), 4.0, 0.0, 1));
  history.add(line(Vector3(1, 0, 1), Vector3(1, 3, 1), 3.0, 1.0, 2));
  // At t = 2 the vehicle is still on plan 1 (x = 2): plan 2 was discarded as late (App. C.5.2).
  const ProjectedState p = history.project({2.0, Vector3(2, 0, 1), Vector3(1, 0, 0)}, 2.5, 0, 0.05);
  EXPECT_EQ(p.projection, Projection::kOpenLoop);
  EXPECT_NEAR((p.state[0] - Vector3(2.5, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(history.size(), 1U);
}

TEST(PlanHistory, FallsBackToClosedLoopWhenNoPlanMatches) {
  PlanHistory history;
  history.add(line(Vector3(0, 0, 1), Vector3(4, 0, 1), 4.0, 0.0, 1));
  // Tracking error beyond the tolerance: extrapolate the measurement at constant velocity.
  const ProjectedState p = history.project({1.0, Vector3(1, 0.5, 1), Vector3(0, 1, 0)}, 1.5, 2, 0.05);
  EXPECT_EQ(p.projection, Projection::kClosedLoop);
  ASSERT_EQ(p.state.size(), 3U);
  EXPECT_NEAR((p.state[0] - Vector3(1, 1, 1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(p.state[1], Vector3(0, 1, 0));
  EXPECT_EQ(p.state[2], Vector3::Zero());
  EXPECT_TRUE(p.previous.empty());
  EXPECT_EQ(history.size(), 0U);
}

TEST(PlanHistory, KeepsOnlyItsCapacity) {
  PlanHistory history(3);
  for (int i = 0; i < 5; ++i) {
    history.add(line(Vector3(i, 0, 1), Vector3(i + 1, 0, 1), 1.0, i, static_cast<std::uint64_t>(i)));
  }
  EXPECT_EQ(history.size(), 3U);
}

}  // namespace
}  // namespace mrnav::planning
