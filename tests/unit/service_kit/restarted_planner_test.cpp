// What a restarted medium_horizon_planner and its teammates do with their DSHTs (Sec. 5.5.3,
// docs/faults.md "A restarted planner"): the restarted process builds a fresh
// HyperplaneTrajectories starting at t = 0 as the service does, and first senses its teammates
// mid-run; the teammates keep theirs, in which the crashed robot went silent.
#include "planning/dsht/hyperplane_trajectories.hpp"
#include "service_kit/dsht_guard.hpp"

#include <gtest/gtest.h>

namespace mrnav::planning::dsht {
namespace {

constexpr RobotId kRestarted{2};
constexpr RobotId kMate{5};
constexpr double kRate = 10.0;

DshtConfig config() {
  DshtConfig c;
  c.detection_rate = kRate;
  return c;
}

geometry::AlignedBox cubeAt(double x, double y) {
  return geometry::AlignedBox::fromCenterSize(Vector3(x, y, 1.0), Vector3::Constant(0.2));
}

// Robot kRestarted moves along +x, kMate along -y: a different plane at every frame.
geometry::AlignedBox restartedAt(int k) { return cubeAt(-3.0 + 0.1 * k, 0.0); }
geometry::AlignedBox mateAt(int k) { return cubeAt(0.5, 3.0 - 0.1 * k); }

TEST(RestartedPlanner, HoldsUntilEveryTeammateSignalsAfterTheRestart) {
  HyperplaneTrajectories restarted(kRestarted, config(), 0.0);
  // First frame at t = 8 s: the frames since T_ij = 0 were never stored.
  EXPECT_EQ(restarted.addSample(8.0, kMate, restartedAt(80), mateAt(80)), SampleOutcome::kResetAfterGap);
  for (int k = 81; k <= 85; ++k) {
    EXPECT_EQ(restarted.addSample(k / kRate, kMate, restartedAt(k), mateAt(k)), SampleOutcome::kRecorded);
    const ActiveSet held = restarted.activeSet(k / kRate + 0.01);
    EXPECT_FALSE(held.ready()) << "t = " << k / kRate;
    ASSERT_EQ(held.holding_on.size(), 1U);
    EXPECT_EQ(held.holding_on[0], kMate);
  }
  // A signal stamped before the restart frame does not make the window complete.
  EXPECT_EQ(restarted.onSuccessSignal({kMate, 7.5}), SignalOutcome::kApplied);
  EXPECT_FALSE(restarted.activeSet(8.56).ready());
  // The teammate's first success after the restart: plan with the frames from its stamp on.
  EXPECT_EQ(restarted.onSuccessSignal({kMate, 8.2}), SignalOutcome::kApplied);
  const ActiveSet ready = restarted.activeSet(8.57);
  ASSERT_TRUE(ready.ready());
  EXPECT_NEAR(ready.information_time, 8.5, 1e-9);
  EXPECT_EQ(ready.constraints.size(), 4U);  // frames 8.2, 8.3, 8.4, 8.5
}

TEST(RestartedPlanner, DoesNotPlanBeforeItHasSensedEveryTeammate) {
  HyperplaneTrajectories restarted(kRestarted, config(), 0.0);
  // Before the first frame the set is "ready" with no constraint at all.
  const ActiveSet empty = restarted.activeSet(2.9);
  EXPECT_TRUE(empty.ready());
  EXPECT_TRUE(empty.constraints.empty());
  EXPECT_FALSE(service_kit::mayPlanWith(empty, restarted, 3));
  EXPECT_TRUE(service_kit::mayPlanWith(empty, restarted, 1));  // alone: nothing to wait for
  // Two teammates sensed from t = 3 s and both signalled after it: plan.
  const RobotId other{7};
  for (int k = 30; k <= 33; ++k) {
    restarted.addSample(k / kRate, kMate, restartedAt(k), mateAt(k));
    if (k == 30) {
      EXPECT_FALSE(service_kit::mayPlanWith(restarted.activeSet(3.01), restarted, 3));
    }
    restarted.addSample(k / kRate, other, restartedAt(k), cubeAt(-0.5, -3.0 + 0.1 * k));
  }
  EXPECT_EQ(restarted.onSuccessSignal({kMate, 3.1}), SignalOutcome::kApplied);
  EXPECT_FALSE(service_kit::mayPlanWith(restarted.activeSet(3.35), restarted, 3));
  EXPECT_EQ(restarted.onSuccessSignal({other, 3.2}), SignalOutcome::kApplied);
  const ActiveSet ready = restarted.activeSet(3.36);
  EXPECT_TRUE(service_kit::mayPlanWith(ready, restarted, 3));
  EXPECT_EQ(ready.constraints.size(), 3U + 2U);  // kMate 3.1-3.3, other 3.2-3.3
}

TEST(RestartedPlanner, TeammatesKeepEveryPlaneSinceTheSilentRobotsLastSignal) {
  HyperplaneTrajectories mate(kMate, config(), 0.0);
  for (int k = 0; k <= 30; ++k) {
    mate.addSample(k / kRate, kRestarted, mateAt(k), restartedAt(k));
  }
  EXPECT_EQ(mate.onSuccessSignal({kRestarted, 2.5}), SignalOutcome::kApplied);
  // The robot's planner dies at t = 3 s: no signal until its restart. Its mate keeps sensing it
  // (the world still publishes its state) and keeps every plane since T_ij = 2.5 s.
  for (int k = 31; k <= 90; ++k) {
    mate.addSample(k / kRate, kRestarted, mateAt(k), restartedAt(k));
  }
  const ActiveSet set = mate.activeSet(9.05);
  ASSERT_TRUE(set.ready());
  EXPECT_EQ(set.constraints.size(), 66U);  // frames 2.5 ... 9.0
  ASSERT_TRUE(mate.tailTime(kRestarted).has_value());
  EXPECT_NEAR(*mate.tailTime(kRestarted), 2.5, 1e-9);
}

}  // namespace
}  // namespace mrnav::planning::dsht
