#include "planning/dsht/hyperplane_trajectories.hpp"
#include "planning/dsht/mutual_separation.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace mrnav::planning::dsht {
namespace {

using collision::SeparationStatus;
using geometry::AlignedBox;
using geometry::Hyperplane;

constexpr RobotId kEgo{7};
constexpr RobotId kMate{3};
constexpr RobotId kOther{12};
constexpr double kRate = 30.0;

double frameTime(int k) { return k / kRate; }

// A distinct plane per frame, so that runs never merge unless a test wants them to.
Hyperplane planeAt(int k) { return Hyperplane(Vector3(1.0, 0.01 * k, 0.0), 0.1 * k); }

AlignedBox cubeAt(const Vector3& centre, double size = 0.3) {
  return AlignedBox::fromCenterSize(centre, Vector3::Constant(size));
}

DshtConfig config(int capacity = 900, double bound = 0.0) {
  DshtConfig c;
  c.detection_rate = kRate;
  c.capacity_per_teammate = capacity;
  c.max_success_interval = bound;
  return c;
}

void addFrames(HyperplaneTrajectories& dsht, RobotId mate, int first, int last) {
  for (int k = first; k <= last; ++k) {
    ASSERT_EQ(dsht.addPlane(frameTime(k), mate, planeAt(k)), SampleOutcome::kRecorded) << k;
  }
}

// --- Omega -------------------------------------------------------------------------------------

class DshtOmega : public ::testing::TestWithParam<SeparatorKind> {};

TEST_P(DshtOmega, BothRobotsOfAPairGetTheExactlyNegatedPlane) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> coord(-20.0, 20.0);
  std::uniform_real_distribution<double> size(0.05, 1.5);
  std::uniform_int_distribution<std::uint32_t> id(0, 100);
  int separated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const AlignedBox a = AlignedBox::fromCenterSize(
        Vector3(coord(rng), coord(rng), coord(rng)), Vector3(size(rng), size(rng), size(rng)));
    const AlignedBox b = AlignedBox::fromCenterSize(
        Vector3(coord(rng), coord(rng), coord(rng)), Vector3(size(rng), size(rng), size(rng)));
    const RobotId ia{id(rng)};
    RobotId ib{id(rng)};
    if (ib == ia) {
      ib.value = ia.value + 1;
    }
    const MutualSeparation ab = mutualSeparation(GetParam(), ia, a, ib, b);
    const MutualSeparation ba = mutualSeparation(GetParam(), ib, b, ia, a);
    ASSERT_TRUE(ab.ok());
    ASSERT_TRUE(ba.ok());
    EXPECT_TRUE(ab.plane == ba.plane.flipped()) << trial;
    EXPECT_TRUE(ab.plane.flipped() == ba.plane) << trial;
    EXPECT_EQ(ab.margin, ba.margin);
    EXPECT_EQ(ab.status, ba.status);
    // Deterministic: the same call gives the same bits.
    EXPECT_TRUE(mutualSeparation(GetParam(), ia, a, ib, b).plane == ab.plane);
    if (ab.status == SeparationStatus::kSeparated) {
      ++separated;
      for (const Vector3& v : a.vertices()) {
        EXPECT_LE(ab.plane.signedDistance(v), 1e-9);
      }
      for (const Vector3& v : b.vertices()) {
        EXPECT_GE(ab.plane.signedDistance(v), -1e-9);
      }
    }
  }
  EXPECT_GT(separated, 1500);
}

TEST_P(DshtOmega, EqualShapesStillGiveNegatedPlanes) {
  const AlignedBox box = cubeAt(Vector3(1.0, 2.0, 3.0));
  const MutualSeparation ab = mutualSeparation(GetParam(), kMate, box, kEgo, box);
  const MutualSeparation ba = mutualSeparation(GetParam(), kEgo, box, kMate, box);
  if (GetParam() == SeparatorKind::kVoronoi) {
    EXPECT_EQ(ab.status, SeparationStatus::kInvalidInput);  // coincident centres
    EXPECT_FALSE(ba.ok());
  } else {
    EXPECT_EQ(ab.status, SeparationStatus::kOverlapping);
    EXPECT_TRUE(ab.plane == ba.plane.flipped());
  }
}

TEST_P(DshtOmega, RejectsEqualRobotIds) {
  const MutualSeparation s =
      mutualSeparation(GetParam(), kEgo, cubeAt(Vector3::Zero()), kEgo, cubeAt(Vector3::UnitX()));
  EXPECT_EQ(s.status, SeparationStatus::kInvalidInput);
  EXPECT_TRUE(std::isnan(s.margin));
}

INSTANTIATE_TEST_SUITE_P(Kinds, DshtOmega,
                         ::testing::Values(SeparatorKind::kVoronoi, SeparatorKind::kSvm),
                         [](const auto& param_info) {
                           return std::string(toString(param_info.param));
                         });

TEST(DshtVoronoi, EqualRadiiGiveTheBisectorOfTheCentres) {
  const Vector3 ca(1.0, -2.0, 0.5);
  const Vector3 cb(4.0, 2.0, 0.5);
  const MutualSeparation s =
      mutualSeparation(SeparatorKind::kVoronoi, kMate, cubeAt(ca), kEgo, cubeAt(cb));
  ASSERT_EQ(s.status, SeparationStatus::kSeparated);
  EXPECT_NEAR(s.plane.signedDistance(ca), -2.5, 1e-12);
  EXPECT_NEAR(s.plane.signedDistance(cb), 2.5, 1e-12);
  EXPECT_NEAR(s.plane.signedDistance(0.5 * (ca + cb)), 0.0, 1e-12);
  EXPECT_NEAR(s.margin, 5.0 - 0.3 * std::sqrt(3.0), 1e-12);
}

TEST(DshtVoronoi, UnequalRadiiSplitTheGapBetweenTheSpheresEqually) {
  const AlignedBox small = cubeAt(Vector3::Zero(), 0.2);
  const AlignedBox large = cubeAt(Vector3(3.0, 0.0, 0.0), 1.0);
  const double r_small = 0.1 * std::sqrt(3.0);
  const double r_large = 0.5 * std::sqrt(3.0);
  const double gap = 3.0 - r_small - r_large;
  const MutualSeparation s = mutualSeparation(SeparatorKind::kVoronoi, kMate, small, kEgo, large);
  EXPECT_NEAR(s.plane.signedDistance(Vector3::Zero()), -(r_small + 0.5 * gap), 1e-12);
  EXPECT_NEAR(s.plane.signedDistance(Vector3(3.0, 0.0, 0.0)), r_large + 0.5 * gap, 1e-12);
}

TEST(DshtSeparatorKind, NamesRoundTrip) {
  for (const SeparatorKind kind : {SeparatorKind::kVoronoi, SeparatorKind::kSvm}) {
    SeparatorKind parsed = kind == SeparatorKind::kSvm ? SeparatorKind::kVoronoi
                                                       : SeparatorKind::kSvm;
    ASSERT_TRUE(parseEnum(toString(kind), parsed));
    EXPECT_EQ(parsed, kind);
  }
  SeparatorKind unchanged = SeparatorKind::kSvm;
  EXPECT_FALSE(parseEnum("qp", unchanged));
}

// --- Config ------------------------------------------------------------------------------------

TEST(DshtConfig, LoadsFromYamlAndRejectsBadValuesWithPaths) {
  const DshtConfig loaded = core::loadConfig<DshtConfig>(
      YAML::Load("{detection_rate: 20, separator: voronoi, max_success_interval: 2.0}"), "dsht");
  EXPECT_EQ(loaded.detection_rate, 20.0);
  EXPECT_EQ(loaded.separator, SeparatorKind::kVoronoi);
  EXPECT_EQ(loaded.max_success_interval, 2.0);

  DshtConfig bad;
  bad.detection_rate = -1.0;
  bad.capacity_per_teammate = 1;
  try {
    core::validateConfig(bad, "dsht");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 2U);
    EXPECT_NE(e.violations()[0].find("dsht.detection_rate"), std::string::npos);
    EXPECT_NE(e.violations()[1].find("dsht.capacity_per_teammate"), std::string::npos);
  }
}

TEST(DshtConfig, BoundNeedsACapacityThatNeverBinds) {
  DshtConfig c = config(61, 2.0);  // U * rate + 2 = 62 runs
  EXPECT_THROW(core::validateConfig(c), core::ConfigError);
  c.capacity_per_teammate = 62;
  EXPECT_NO_THROW(core::validateConfig(c));
  EXPECT_THROW(HyperplaneTrajectories(kEgo, config(61, 2.0)), core::ConfigError);
}

// --- Trajectories and the active set -----------------------------------------------------------

TEST(DshtTrajectories, ActiveSetHoldsEveryFrameSinceTheStart) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 9);
  const ActiveSet set = dsht.activeSet(frameTime(9));
  ASSERT_TRUE(set.ready());
  ASSERT_EQ(set.constraints.size(), 10U);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(set.constraints[static_cast<std::size_t>(k)].teammate, kMate);
    EXPECT_TRUE(set.constraints[static_cast<std::size_t>(k)].plane == planeAt(k));
  }
  EXPECT_EQ(set.information_time, frameTime(9));
  EXPECT_EQ(dsht.tailTime(kMate), 0.0);
}

TEST(DshtTrajectories, BitIdenticalConsecutivePlanesShareOneRun) {
  HyperplaneTrajectories dsht(kEgo, config());
  const AlignedBox ego = cubeAt(Vector3::Zero());
  const AlignedBox mate = cubeAt(Vector3(1.0, 0.5, 0.0));
  EXPECT_EQ(dsht.addSample(frameTime(0), kMate, ego, mate), SampleOutcome::kRecorded);
  for (int k = 1; k < 5; ++k) {
    EXPECT_EQ(dsht.addSample(frameTime(k), kMate, ego, mate), SampleOutcome::kMerged);
  }
  EXPECT_EQ(dsht.addSample(frameTime(5), kMate, ego, cubeAt(Vector3(1.0, 0.6, 0.0))),
            SampleOutcome::kRecorded);
  const std::vector<PlaneRun> runs = dsht.runs(kMate);
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0].first_time, frameTime(0));
  EXPECT_EQ(runs[0].last_time, frameTime(4));
  EXPECT_EQ(dsht.stats().samples_merged, 4U);
}

TEST(DshtTrajectories, InformationTimeIsTheNewestFrameOfEveryTeammate) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 5);
  addFrames(dsht, kOther, 0, 3);
  const ActiveSet set = dsht.activeSet(frameTime(5));
  ASSERT_TRUE(set.ready());
  EXPECT_EQ(set.information_time, frameTime(3));
  EXPECT_EQ(set.constraints.size(), 10U);
  EXPECT_EQ(set.constraints.front().teammate, kMate);  // ordered by teammate id
  EXPECT_EQ(set.constraints.back().teammate, kOther);
}

TEST(DshtTrajectories, FrameFeedSkipsTheEgoRobot) {
  HyperplaneTrajectories dsht(kEgo, config());
  std::vector<SensedRobot> robots(3);
  robots[0] = {kMate, cubeAt(Vector3(1, 0, 0)), Vector3(1, 0, 0)};
  robots[1] = {kEgo, cubeAt(Vector3::Zero()), Vector3::Zero()};
  robots[2] = {kOther, cubeAt(Vector3(0, 1, 0)), Vector3(0, 1, 0)};
  EXPECT_EQ(dsht.addFrame(0.0, cubeAt(Vector3::Zero()), robots), 0);
  EXPECT_EQ(dsht.teammates(), (std::vector<RobotId>{kMate, kOther}));
  EXPECT_EQ(dsht.stats().samples_rejected, 0U);
}

// --- Pruning and the max() rule (Sec. 5.5.3) ---------------------------------------------------

TEST(DshtPruning, SignalDiscardsPlanesBeforeItsStampAndKeepsTheStampFrame) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 9);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(4)}), SignalOutcome::kApplied);
  EXPECT_EQ(dsht.tailTime(kMate), frameTime(4));
  const ActiveSet set = dsht.activeSet(frameTime(9));
  ASSERT_TRUE(set.ready());
  ASSERT_EQ(set.constraints.size(), 6U);
  EXPECT_TRUE(set.constraints.front().plane == planeAt(4));
  EXPECT_EQ(dsht.stats().planes_pruned_by_signal, 4U);
}

TEST(DshtPruning, SignalInsideAMergedRunTrimsItsStart) {
  HyperplaneTrajectories dsht(kEgo, config());
  for (int k = 0; k < 6; ++k) {
    dsht.addPlane(frameTime(k), kMate, planeAt(0));
  }
  ASSERT_EQ(dsht.runCount(kMate), 1);
  dsht.onSuccessSignal({kMate, frameTime(2)});
  const std::vector<PlaneRun> runs = dsht.runs(kMate);
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].first_time, frameTime(2));
  EXPECT_EQ(dsht.stats().planes_pruned_by_signal, 2U);
}

TEST(DshtPruning, ReorderedOlderSignalIsIgnoredByTheMaxRule) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 9);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(6)}), SignalOutcome::kApplied);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(3)}), SignalOutcome::kStale);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(6)}), SignalOutcome::kStale);  // duplicate
  EXPECT_EQ(dsht.tailTime(kMate), frameTime(6));
  EXPECT_EQ(dsht.runCount(kMate), 4);
  EXPECT_EQ(dsht.stats().signals_stale, 2U);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(8)}), SignalOutcome::kApplied);
  EXPECT_EQ(dsht.runCount(kMate), 2);
}

TEST(DshtPruning, SignalsFromDifferentTeammatesAreIndependent) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 4);
  addFrames(dsht, kOther, 0, 4);
  dsht.onSuccessSignal({kOther, frameTime(3)});
  EXPECT_EQ(dsht.runCount(kMate), 5);
  EXPECT_EQ(dsht.runCount(kOther), 2);
}

TEST(DshtPruning, SignalBeforeAnySampleSetsTheTail) {
  HyperplaneTrajectories dsht(kEgo, config());
  EXPECT_EQ(dsht.onSuccessSignal({kMate, frameTime(5)}), SignalOutcome::kApplied);
  EXPECT_TRUE(dsht.activeSet(0.0).ready());  // signal-only teammate: not sensed, no constraints
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(dsht.addPlane(frameTime(k), kMate, planeAt(k)), SampleOutcome::kBeforeTail);
  }
  EXPECT_EQ(dsht.activeSet(frameTime(4)).status, ActiveSetStatus::kHold);  // sensed, nothing kept
  EXPECT_EQ(dsht.addPlane(frameTime(5), kMate, planeAt(5)), SampleOutcome::kRecorded);
  const ActiveSet set = dsht.activeSet(frameTime(5));
  ASSERT_TRUE(set.ready());
  EXPECT_EQ(set.constraints.size(), 1U);
}

TEST(DshtPruning, SignalBeyondTheNewestFrameHoldsUntilThatFrameIsSensed) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 3);
  dsht.onSuccessSignal({kMate, frameTime(5)});
  const ActiveSet held = dsht.activeSet(frameTime(4));
  EXPECT_EQ(held.status, ActiveSetStatus::kHold);
  EXPECT_EQ(held.holding_on, std::vector<RobotId>{kMate});
  EXPECT_TRUE(held.constraints.empty());
  EXPECT_EQ(dsht.addPlane(frameTime(4), kMate, planeAt(4)), SampleOutcome::kBeforeTail);
  EXPECT_EQ(dsht.addPlane(frameTime(5), kMate, planeAt(5)), SampleOutcome::kRecorded);
  EXPECT_TRUE(dsht.activeSet(frameTime(5)).ready());
}

// --- Upper bound U (Sec. 5.5.3) ----------------------------------------------------------------

TEST(DshtBound, DiscardsPlanesOlderThanNowMinusU) {
  HyperplaneTrajectories dsht(kEgo, config(900, 0.5));
  addFrames(dsht, kMate, 0, 60);
  // addPlane at frame 60 already applied T_ij = 2.0 - 0.5 = 1.5 s = frame 45.
  EXPECT_EQ(dsht.tailTime(kMate), frameTime(45));
  const ActiveSet set = dsht.activeSet(frameTime(60));
  ASSERT_TRUE(set.ready());
  ASSERT_EQ(set.constraints.size(), 16U);  // frames 45..60: the frame at T~ - U is kept
  EXPECT_TRUE(set.constraints.front().plane == planeAt(45));
  EXPECT_EQ(dsht.stats().planes_pruned_by_bound, 45U);
  // Time alone advances T_ij at extraction, without any sample or signal.
  EXPECT_TRUE(dsht.activeSet(frameTime(70)).status == ActiveSetStatus::kReady);
  EXPECT_EQ(dsht.tailTime(kMate), frameTime(55));
}

TEST(DshtBound, WithoutUPlanesStayUntilASignal) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 60);
  EXPECT_EQ(dsht.activeSet(100.0).constraints.size(), 61U);
  EXPECT_EQ(dsht.stats().planes_pruned_by_bound, 0U);
}

TEST(DshtBound, OwnSuccessLaterThanUAfterThePreviousStampIsCounted) {
  HyperplaneTrajectories dsht(kEgo, config(900, 0.5));
  addFrames(dsht, kMate, 0, 3);
  const ActiveSet first = dsht.activeSet(frameTime(3));
  ASSERT_TRUE(first.ready());
  const OwnSuccess ok = dsht.onOwnPlanSuccess(first.information_time, 0.4);  // 0.4 - 0 <= U
  EXPECT_TRUE(ok.accepted);
  EXPECT_FALSE(ok.bound_violated);
  EXPECT_EQ(ok.signal.robot, kEgo);
  EXPECT_EQ(ok.signal.stamp, frameTime(3));
  addFrames(dsht, kMate, 4, 12);
  const ActiveSet second = dsht.activeSet(frameTime(12));
  const OwnSuccess late = dsht.onOwnPlanSuccess(second.information_time, frameTime(3) + 0.6);
  EXPECT_TRUE(late.accepted);
  EXPECT_TRUE(late.bound_violated);
  EXPECT_EQ(dsht.stats().own_bound_violations, 1U);
  EXPECT_NEAR(dsht.ownStampAge(1.0), 1.0 - frameTime(12), 1e-12);
}

TEST(DshtOwnSuccess, StampsMustNotDecreaseAndMustHaveBeenHandedOut) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 5);
  EXPECT_FALSE(dsht.onOwnPlanSuccess(frameTime(2), 0.5).accepted);  // no active set yet
  const ActiveSet set = dsht.activeSet(frameTime(5));
  EXPECT_FALSE(dsht.onOwnPlanSuccess(frameTime(6), 0.5).accepted);  // beyond the information
  EXPECT_TRUE(dsht.onOwnPlanSuccess(set.information_time, 0.5).accepted);
  // A second plan started within the same frame has the same information.
  EXPECT_TRUE(dsht.onOwnPlanSuccess(set.information_time, 0.6).accepted);
  EXPECT_FALSE(dsht.onOwnPlanSuccess(frameTime(4), 0.6).accepted);  // Remark 3
  EXPECT_FALSE(dsht.onOwnPlanSuccess(std::nan(""), 0.6).accepted);
  EXPECT_EQ(dsht.stats().own_rejected, 4U);
  EXPECT_EQ(dsht.stats().own_successes, 2U);
}

// --- Repeated signals (docs/dsht.md "Repeated signals") -----------------------------------------

TEST(DshtRepeatedSignals, CurrentSignalIsTheNewestAcceptedStamp) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 5);
  EXPECT_FALSE(dsht.currentSignal().has_value());  // the stationary start: nothing to repeat
  const ActiveSet first = dsht.activeSet(frameTime(3));
  ASSERT_TRUE(dsht.onOwnPlanSuccess(first.information_time, 0.2).accepted);
  ASSERT_TRUE(dsht.currentSignal().has_value());
  EXPECT_EQ(dsht.currentSignal()->robot, kEgo);
  EXPECT_DOUBLE_EQ(dsht.currentSignal()->stamp, frameTime(5));
  addFrames(dsht, kMate, 6, 9);
  const ActiveSet second = dsht.activeSet(frameTime(9));
  EXPECT_FALSE(dsht.onOwnPlanSuccess(frameTime(2), 0.4).accepted);  // rejected: no change
  EXPECT_DOUBLE_EQ(dsht.currentSignal()->stamp, frameTime(5));
  ASSERT_TRUE(dsht.onOwnPlanSuccess(second.information_time, 0.4).accepted);
  EXPECT_DOUBLE_EQ(dsht.currentSignal()->stamp, frameTime(9));
}

// Robot A succeeds once, its signal is lost, and then A fails for good (held back, late plans):
// A broadcasts no new signal. Without repeats teammate B's tail T_BA never reaches A's executing
// stamp and B keeps, and adds to, planes A's plan no longer needs (the overconstraint that
// deadlocked the 8-robot stack). Repeating A's newest signal once per period over a medium that
// drops 75 % of the messages brings T_BA to the stamp, and never beyond it (safety).
void runLostLastSignal(bool repeat, double& tail, int& runs) {
  HyperplaneTrajectories a(kEgo, config());
  HyperplaneTrajectories b(kMate, config());
  std::mt19937 rng(16);
  std::bernoulli_distribution dropped(0.75);
  double stamp = 0.0;
  for (int k = 0; k <= 300; ++k) {
    ASSERT_EQ(a.addPlane(frameTime(k), kMate, planeAt(k)), SampleOutcome::kRecorded) << k;
    ASSERT_EQ(b.addPlane(frameTime(k), kEgo, planeAt(k).flipped()), SampleOutcome::kRecorded) << k;
    if (k == 30) {
      const ActiveSet set = a.activeSet(frameTime(k));
      ASSERT_TRUE(set.ready());
      const OwnSuccess own = a.onOwnPlanSuccess(set.information_time, frameTime(k) + 0.1);
      ASSERT_TRUE(own.accepted);
      stamp = own.signal.stamp;  // the broadcast of this success is lost
    } else if (repeat && k > 30 && k % 3 == 0) {  // one planning period = 3 frames, no success
      const std::optional<SuccessSignal> again = a.currentSignal();
      ASSERT_TRUE(again.has_value());
      if (!dropped(rng)) {
        (void)b.onSuccessSignal(*again);
      }
    }
    ASSERT_LE(*b.tailTime(kEgo), stamp + 1e-12) << "T_BA passed A's executing stamp at frame " << k;
  }
  tail = *b.tailTime(kEgo);
  runs = b.runCount(kEgo);
  EXPECT_DOUBLE_EQ(stamp, frameTime(30));
}

TEST(DshtRepeatedSignals, RepeatsBringTheTailToTheExecutingStampAfterALostSignal) {
  double tail = -1.0;
  int runs = 0;
  runLostLastSignal(false, tail, runs);
  EXPECT_DOUBLE_EQ(tail, 0.0);  // stuck at the start: every plane since it constrains B
  EXPECT_EQ(runs, 301);
  runLostLastSignal(true, tail, runs);
  EXPECT_DOUBLE_EQ(tail, frameTime(30));
  EXPECT_EQ(runs, 301 - 30);
}

// --- Capacity, gaps and holding ----------------------------------------------------------------

TEST(DshtCapacity, FullTrajectoryResetsAndHoldsUntilTheTailPassesTheReset) {
  HyperplaneTrajectories dsht(kEgo, config(4));
  addFrames(dsht, kMate, 0, 3);
  EXPECT_EQ(dsht.addPlane(frameTime(4), kMate, planeAt(4)), SampleOutcome::kResetAtCapacity);
  EXPECT_EQ(dsht.runCount(kMate), 1);
  EXPECT_EQ(dsht.stats().capacity_resets, 1U);
  EXPECT_EQ(dsht.activeSet(frameTime(4)).status, ActiveSetStatus::kHold);
  // The teammate may execute a plan stamped at frames 0..3, which were discarded: keep holding.
  dsht.onSuccessSignal({kMate, frameTime(3)});
  EXPECT_EQ(dsht.activeSet(frameTime(4)).status, ActiveSetStatus::kHold);
  EXPECT_EQ(dsht.addPlane(frameTime(5), kMate, planeAt(5)), SampleOutcome::kRecorded);
  dsht.onSuccessSignal({kMate, frameTime(4)});
  const ActiveSet set = dsht.activeSet(frameTime(5));
  ASSERT_TRUE(set.ready());
  EXPECT_EQ(set.constraints.size(), 2U);
  EXPECT_EQ(dsht.stats().holds, 2U);
}

TEST(DshtCapacity, MergedRunsDoNotUseCapacity) {
  HyperplaneTrajectories dsht(kEgo, config(2));
  for (int k = 0; k < 100; ++k) {
    EXPECT_NE(dsht.addPlane(frameTime(k), kMate, planeAt(k < 50 ? 0 : 1)),
              SampleOutcome::kResetAtCapacity);
  }
  EXPECT_EQ(dsht.runCount(kMate), 2);
  EXPECT_TRUE(dsht.activeSet(frameTime(99)).ready());
}

TEST(DshtCapacity, MemoryStaysBoundedWhenEverySignalIsLost) {
  HyperplaneTrajectories dsht(kEgo, config(8));
  for (int k = 0; k < 1000; ++k) {
    dsht.addPlane(frameTime(k), kMate, planeAt(k));
    EXPECT_LE(dsht.runCount(kMate), 8);
  }
  EXPECT_EQ(dsht.stats().capacity_resets, 124U);  // frames 8, 16, ..., 992
}

TEST(DshtGaps, MissingFrameResetsAndHolds) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 2);
  EXPECT_EQ(dsht.addPlane(frameTime(4), kMate, planeAt(4)), SampleOutcome::kResetAfterGap);
  EXPECT_EQ(dsht.runCount(kMate), 1);
  EXPECT_EQ(dsht.activeSet(frameTime(4)).status, ActiveSetStatus::kHold);
  dsht.onSuccessSignal({kMate, frameTime(4)});
  EXPECT_TRUE(dsht.activeSet(frameTime(4)).ready());
  EXPECT_EQ(dsht.stats().gaps, 1U);
}

TEST(DshtGaps, FirstSampleAfterTheStartIsAGap) {
  HyperplaneTrajectories dsht(kEgo, config(), 1.0);
  EXPECT_EQ(dsht.addPlane(1.0 + frameTime(3), kMate, planeAt(3)), SampleOutcome::kResetAfterGap);
  EXPECT_EQ(dsht.activeSet(1.1).status, ActiveSetStatus::kHold);
  HyperplaneTrajectories on_time(kEgo, config(), 1.0);
  EXPECT_EQ(on_time.addPlane(0.9, kMate, planeAt(0)), SampleOutcome::kBeforeTail);
  EXPECT_EQ(on_time.addPlane(1.0, kMate, planeAt(1)), SampleOutcome::kRecorded);
  EXPECT_TRUE(on_time.activeSet(1.0).ready());
}

TEST(DshtGaps, FailedOmegaIsAMissingFrame) {
  HyperplaneTrajectories dsht(kEgo, [] {
    DshtConfig c = config();
    c.separator = SeparatorKind::kVoronoi;
    return c;
  }());
  const AlignedBox ego = cubeAt(Vector3::Zero());
  EXPECT_EQ(dsht.addSample(0.0, kMate, ego, cubeAt(Vector3::UnitX())), SampleOutcome::kRecorded);
  EXPECT_EQ(dsht.addSample(frameTime(1), kMate, ego, ego), SampleOutcome::kInvalidGap);
  EXPECT_EQ(dsht.runCount(kMate), 0);
  EXPECT_EQ(dsht.activeSet(frameTime(1)).status, ActiveSetStatus::kHold);
  EXPECT_EQ(dsht.addSample(frameTime(2), kMate, ego, cubeAt(Vector3::UnitY())),
            SampleOutcome::kRecorded);
  EXPECT_EQ(dsht.activeSet(frameTime(2)).status, ActiveSetStatus::kHold);
  dsht.onSuccessSignal({kMate, frameTime(2)});
  EXPECT_TRUE(dsht.activeSet(frameTime(2)).ready());
}

TEST(DshtGaps, OverlappingShapesAreRecordedAndCounted) {
  HyperplaneTrajectories dsht(kEgo, config());
  EXPECT_EQ(dsht.addSample(0.0, kMate, cubeAt(Vector3::Zero()), cubeAt(Vector3(0.1, 0, 0))),
            SampleOutcome::kRecorded);
  EXPECT_EQ(dsht.stats().samples_overlapping, 1U);
}

// --- Bad input ---------------------------------------------------------------------------------

TEST(DshtInput, RejectsAndCountsBadInputWithoutChangingState) {
  HyperplaneTrajectories dsht(kEgo, config());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(dsht.addPlane(0.0, kEgo, planeAt(0)), SampleOutcome::kRejectedInput);
  EXPECT_EQ(dsht.addPlane(nan, kMate, planeAt(0)), SampleOutcome::kRejectedInput);
  EXPECT_EQ(dsht.addPlane(inf, kMate, planeAt(0)), SampleOutcome::kRejectedInput);
  EXPECT_EQ(dsht.addPlane(2e9, kMate, planeAt(0)), SampleOutcome::kRejectedInput);
  addFrames(dsht, kMate, 0, 3);
  EXPECT_EQ(dsht.addPlane(frameTime(3), kMate, planeAt(9)), SampleOutcome::kRejectedOrder);
  EXPECT_EQ(dsht.addPlane(frameTime(1), kMate, planeAt(9)), SampleOutcome::kRejectedOrder);
  EXPECT_EQ(dsht.stats().samples_rejected, 6U);
  EXPECT_EQ(dsht.onSuccessSignal({kEgo, 0.1}), SignalOutcome::kRejected);
  EXPECT_EQ(dsht.onSuccessSignal({kMate, nan}), SignalOutcome::kRejected);
  EXPECT_EQ(dsht.stats().signals_rejected, 2U);
  EXPECT_EQ(dsht.runCount(kMate), 4);
  EXPECT_EQ(dsht.activeSet(nan).status, ActiveSetStatus::kHold);
  EXPECT_TRUE(dsht.activeSet(frameTime(3)).ready());
  EXPECT_THROW(HyperplaneTrajectories(kEgo, config(), nan), std::invalid_argument);
}

TEST(DshtInput, RemovedTeammateNoLongerConstrains) {
  HyperplaneTrajectories dsht(kEgo, config());
  addFrames(dsht, kMate, 0, 3);
  EXPECT_TRUE(dsht.removeTeammate(kMate));
  EXPECT_FALSE(dsht.removeTeammate(kMate));
  EXPECT_TRUE(dsht.activeSet(frameTime(3)).constraints.empty());
  EXPECT_FALSE(dsht.tailTime(kMate).has_value());
}

}  // namespace
}  // namespace mrnav::planning::dsht
