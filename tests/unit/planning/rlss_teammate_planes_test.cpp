#include "planner_conformance.hpp"
#include "planning/rlss/rlss_planner.hpp"
#include "planning/rlss/teammate_planes.hpp"

#include <gtest/gtest.h>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;
using planning::testing::atRest;
using planning::testing::makeTask;

constexpr double kDecel = 0.5 * 4.88;  // robot_plane_braking_fraction * gamma_2

/// A at the origin and B ahead along +x and slightly to +y: 0.4 m apart along x, 5 cm along
/// y, so the SVM normal is nearly +x; velocities head-on along x.
TeammatePair crossing(double speed) {
  TeammatePair pair;
  pair.first = AlignedBox::fromCenterSize(Vector3(0, 0, 2), Vector3::Constant(0.2));
  pair.second = AlignedBox::fromCenterSize(Vector3(0.6, 0.25, 2), Vector3::Constant(0.2));
  pair.first_velocity = Vector3(speed, 0, 0);
  pair.second_velocity = Vector3(-speed, 0, 0);
  return pair;
}

/// Braking robot r asks of plane `sep` [m/s^2]: u^2 / (2 g), g = its distance to the plane.
double braking(const collision::Separation& sep, const AlignedBox& box, const Vector3& v,
               double side) {
  const Vector3 n = side * sep.plane.normal();
  const double g = -(side * sep.plane.offset()) - box.support(n);
  const double u = std::max(0.0, n.dot(v));
  return u * u / (2.0 * g);
}

void expectSeparates(const collision::Separation& sep, const TeammatePair& pair) {
  for (const Vector3& x : pair.first.vertices()) {
    EXPECT_LT(sep.plane.signedDistance(x), 0.0);
  }
  for (const Vector3& x : pair.second.vertices()) {
    EXPECT_GT(sep.plane.signedDistance(x), 0.0);
  }
}

TEST(RlssTeammatePlanes, IsTheSvmWhenBothRobotsCanBrakeForIt) {
  TeammatePair pair = crossing(0.3);
  pair.last_normal = Vector3::UnitY();
  const collision::Separation sep = teammatePlane(pair, kDecel);
  EXPECT_TRUE(sep.plane == collision::svm(pair.first, pair.second).plane);
}

TEST(RlssTeammatePlanes, TurnsFromTheLastPlaneOnlyAsFarAsBothCanBrake) {
  // At 2 m/s head-on, the SVM (normal ~ +x, 0.2 m from each robot) asks 9.8 m/s^2. The last
  // plane was y = 0.15 (the pair was separated along y); the plane turns towards the SVM by the
  // largest step both robots can brake for at 0.5 gamma_2: a quarter of the way.
  TeammatePair pair = crossing(2.0);
  pair.last_normal = Vector3::UnitY();
  const collision::Separation svm = collision::svm(pair.first, pair.second);
  EXPECT_GT(braking(svm, pair.first, pair.first_velocity, 1.0), 4.0 * kDecel);
  const collision::Separation sep = teammatePlane(pair, kDecel);
  ASSERT_EQ(sep.status, collision::SeparationStatus::kSeparated);
  expectSeparates(sep, pair);
  const Vector3 expected = (0.25 * svm.plane.normal() + 0.75 * Vector3::UnitY()).normalized();
  EXPECT_LT((sep.plane.normal() - expected).norm(), 1e-12);
  EXPECT_LE(braking(sep, pair.first, pair.first_velocity, 1.0), kDecel);
  EXPECT_LE(braking(sep, pair.second, pair.second_velocity, -1.0), kDecel);
  // Both approach alike, so the plane lies in the middle of the gap; margin is the gap along
  // the normal.
  const double top = pair.first.support(sep.plane.normal());
  const double bottom = -pair.second.support(-sep.plane.normal());
  EXPECT_NEAR(sep.margin, bottom - top, 1e-12);
  EXPECT_NEAR(sep.plane.signedDistance(pair.first.center()),
              -sep.plane.signedDistance(pair.second.center()), 1e-12);
}

TEST(RlssTeammatePlanes, SplitsTheGapByTheBrakingDistancesWhenTheMiddleIsTooClose) {
  // A at 1.2 m/s along +x towards B at rest, 0.4 m apart along x: A needs 0.295 m to brake at
  // 0.5 gamma_2, more than half the gap. The plane keeps the SVM's normal and lies
  // (0.4 + 0.295) / 2 from A, leaving B the rest of the gap.
  TeammatePair pair = crossing(1.2);
  pair.second = AlignedBox::fromCenterSize(Vector3(0.6, 0.0, 2), Vector3::Constant(0.2));
  pair.second_velocity = Vector3::Zero();
  const collision::Separation svm = collision::svm(pair.first, pair.second);
  const collision::Separation sep = teammatePlane(pair, kDecel);
  EXPECT_LT((sep.plane.normal() - svm.plane.normal()).norm(), 1e-12);
  const double braking_distance = 1.2 * 1.2 / (2.0 * kDecel);
  EXPECT_NEAR(-sep.plane.offset(), 0.1 + 0.5 * (0.4 + braking_distance), 1e-12);
  EXPECT_LE(braking(sep, pair.first, pair.first_velocity, 1.0), kDecel + 1e-9);
  expectSeparates(sep, pair);
  // Slower, A can brake within half the gap: the text's SVM, in the middle.
  TeammatePair slow = pair;
  slow.first_velocity = Vector3(0.8, 0, 0);
  EXPECT_TRUE(teammatePlane(slow, kDecel).plane == svm.plane);
}

TEST(RlssTeammatePlanes, WithoutALastPlaneTakesTheAxisPlaneBothCanBrakeFor) {
  const collision::Separation sep = teammatePlane(crossing(2.0), kDecel);
  EXPECT_LT((sep.plane.normal() - Vector3::UnitY()).norm(), 1e-12);
  EXPECT_NEAR(sep.margin, 0.05, 1e-12);
}

TEST(RlssTeammatePlanes, WhenNoPlaneIsEnoughTakesTheOneAskingLeast) {
  // Boxes apart only along x, head-on at 2 m/s: every candidate asks more than 0.5 gamma_2.
  // The last plane, tilted 45 degrees, halves the approach speed: its excess u^2 / (2 a) - g
  // (0.34 m) is the least, below the SVM's (0.62 m), and it is returned.
  TeammatePair pair = crossing(2.0);
  pair.second = AlignedBox::fromCenterSize(Vector3(0.6, 0.0, 2), Vector3::Constant(0.2));
  pair.last_normal = Vector3(1, 1, 0).normalized();
  const collision::Separation sep = teammatePlane(pair, kDecel);
  EXPECT_LT((sep.plane.normal() - pair.last_normal).norm(), 1e-12);
  expectSeparates(sep, pair);
  const collision::Separation svm = collision::svm(pair.first, pair.second);
  EXPECT_GT(braking(sep, pair.first, pair.first_velocity, 1.0), kDecel);
  const auto excess = [&](const collision::Separation& s) {
    const double u = s.plane.normal().dot(pair.first_velocity);
    return u * u / (2.0 * kDecel) - 0.5 * s.margin;
  };
  EXPECT_NEAR(excess(sep), 0.34, 0.01);
  EXPECT_NEAR(excess(svm), 0.62, 0.01);
}

TEST(RlssTeammatePlanes, UnknownVelocitiesOrOverlapKeepTheSvm) {
  TeammatePair pair = crossing(2.0);
  pair.second_velocity = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(teammatePlane(pair, kDecel).plane == collision::svm(pair.first, pair.second).plane);
  TeammatePair overlap = crossing(2.0);
  overlap.second = overlap.first.translated(Vector3(0.1, 0, 0));
  EXPECT_EQ(teammatePlane(overlap, kDecel).status, collision::SeparationStatus::kOverlapping);
  EXPECT_TRUE(teammatePlane(crossing(2.0), 0.0).plane ==
              collision::svm(crossing(2.0).first, crossing(2.0).second).plane);
}

TEST(RlssPlanner, BothRobotsOfAPairChooseTheSameVelocityAwarePlane) {
  // Robots 1 and 2 head-on along x at 2 m/s, 5 cm apart along y at the second call: each
  // planner estimates both velocities from the two calls' positions and both pick the same
  // plane (opposite sides, bit for bit), which is not the SVM.
  RlssConfig config;
  config.velocity_aware_robot_planes = true;
  const Vector3 a0(-0.2, 0, 2);
  const Vector3 b0(0.8, 0.25, 2);
  const Vector3 va(2, 0, 0);
  RlssPlanner a(makeTask(a0, Vector3(10, 0, 2), 1, 1), config);
  RlssPlanner b(makeTask(b0, Vector3(-10, 0.25, 2), 1, 2), config);
  const AlignedBox shape = makeTask(a0, a0, 1).shape;
  const auto snapshot = [&](const Vector3& self, const Vector3& v, RobotId other_id,
                            const Vector3& other, double t) {
    Snapshot s = atRest(self, 1, t);
    s.state[1] = v;
    s.robots.push_back({other_id, shape.translated(other), other});
    return s;
  };
  for (int k = 0; k < 2; ++k) {
    const double t = 0.1 * k;
    const Vector3 pa = a0 + t * va;
    const Vector3 pb = b0 - t * va;
    (void)a.plan(snapshot(pa, va, RobotId{2}, pb, t));
    (void)b.plan(snapshot(pb, -va, RobotId{1}, pa, t));
    const auto& pa_planes = a.lastDiagnostics().teammate_planes;
    const auto& pb_planes = b.lastDiagnostics().teammate_planes;
    ASSERT_EQ(pa_planes.size(), 1U);
    ASSERT_EQ(pb_planes.size(), 1U);
    EXPECT_TRUE(pa_planes[0].plane == pb_planes[0].plane.flipped()) << k;
    if (k == 1) {
      const collision::Separation svm =
          collision::svm(shape.translated(pa), shape.translated(pb));
      EXPECT_LT(pa_planes[0].plane.normal().dot(svm.plane.normal()), 0.9);
    }
  }
}

}  // namespace
}  // namespace mrnav::planning::rlss
