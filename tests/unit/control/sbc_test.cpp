#include "control/sbc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <limits>
#include <random>
#include <vector>

namespace mrnav::control {
namespace {

constexpr double kRadius = 0.2;

/// A robot of the double-integrator test world: p' = v, v' = u with u held over each step.
struct Body {
  Vector3 p;
  Vector3 v{Vector3::Zero()};
  Vector3 goal;
};

/// Desired acceleration of a PD law towards `goal`, saturated so that the robots insist.
Vector3 towards(const Body& b) {
  Vector3 u = 2.0 * (b.goal - b.p) - 2.0 * b.v;
  return u.norm() > 3.0 ? Vector3(3.0 * u.normalized()) : u;
}

void integrate(Body& b, const Vector3& u, double dt) {
  b.p += b.v * dt + 0.5 * u * dt * dt;
  b.v += u * dt;
}

/// Smallest h and distance margin (|dp| - D_s) over a run.
struct Extremes {
  double min_h{std::numeric_limits<double>::infinity()};
  double min_gap{std::numeric_limits<double>::infinity()};
  int braking{0};
  int modified{0};
};

/// Every robot filters its PD command against all others (teammates), synchronously at dt.
Extremes flyTeam(std::vector<Body>& team, const SbcConfig& cfg, double duration, double dt) {
  const SafetyBarrierFilter filter(cfg);
  const double ds = 2 * kRadius + cfg.margin;
  Extremes e;
  const auto steps = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k < steps; ++k) {
    std::vector<Vector3> u(team.size());
    for (std::size_t i = 0; i < team.size(); ++i) {
      std::vector<SbcNeighbour> others;
      for (std::size_t j = 0; j < team.size(); ++j) {
        if (j != i) {
          others.push_back({NeighbourKind::kTeammate, team[j].p, team[j].v, kRadius, 0.0});
        }
      }
      const SbcResult r = filter.filter({team[i].p, team[i].v, kRadius}, towards(team[i]), others);
      u[i] = r.acceleration;
      e.braking += r.status == SbcStatus::kBraking ? 1 : 0;
      e.modified += r.status == SbcStatus::kModified ? 1 : 0;
      EXPECT_LE(u[i].cwiseAbs().maxCoeff(), cfg.max_acceleration + 1e-9);
    }
    for (std::size_t i = 0; i < team.size(); ++i) {
      integrate(team[i], u[i], dt);
    }
    for (std::size_t i = 0; i < team.size(); ++i) {
      for (std::size_t j = i + 1; j < team.size(); ++j) {
        const Vector3 dp = team[i].p - team[j].p;
        const BarrierTerms t = barrierTerms(dp, team[i].v - team[j].v, 2 * cfg.max_acceleration, ds, cfg.gamma);
        e.min_gap = std::min(e.min_gap, dp.norm() - ds);
        e.min_h = std::min(e.min_h, t.h);
      }
    }
  }
  return e;
}

TEST(SafetyBarrier, BarrierTermsSatisfyTheDerivativeIdentity) {
  // h' + gamma h^3 = (dp'du + b) / |dp| along a double-integrator motion.
  const double a = 4.0;
  const double ds = 0.5;
  const double gamma = 0.2;
  const Vector3 dp(1.5, -0.4, 0.3);
  const Vector3 dv(-0.8, 0.5, 0.1);
  const Vector3 du(0.3, -1.1, 0.7);
  const double eps = 1e-6;
  const BarrierTerms t0 = barrierTerms(dp, dv, a, ds, gamma);
  const BarrierTerms tp = barrierTerms(dp + dv * eps + 0.5 * du * eps * eps, dv + du * eps, a, ds, gamma);
  const BarrierTerms tm = barrierTerms(dp - dv * eps + 0.5 * du * eps * eps, dv - du * eps, a, ds, gamma);
  const double h_dot = (tp.h - tm.h) / (2 * eps);
  EXPECT_NEAR(h_dot + gamma * std::pow(t0.h, 3), (dp.dot(du) + t0.b) / dp.norm(), 1e-6);
  EXPECT_NEAR(t0.h, std::sqrt(2 * a * (dp.norm() - ds)) + dp.dot(dv) / dp.norm(), 1e-12);
  EXPECT_FALSE(t0.inside);
}

TEST(SafetyBarrier, TeammatesShareTheRowAndObstaclesTakeItWhole) {
  SbcConfig cfg;
  const SafetyBarrierFilter filter(cfg);
  const SbcEgo ego{Vector3::Zero(), Vector3(1, 0, 0), kRadius};
  const Vector3 other(2, 0, 0);
  const std::vector<HalfSpace> team = filter.rows(ego, {{NeighbourKind::kTeammate, other, Vector3(-1, 0, 0), kRadius, 0.0}});
  const std::vector<HalfSpace> dyn =
      filter.rows(ego, {{NeighbourKind::kDynamicObstacle, other, Vector3(-1, 0, 0), kRadius, 0.0}});
  const std::vector<HalfSpace> stat = filter.rows(ego, {{NeighbourKind::kStaticObstacle, other, Vector3(-1, 0, 0), kRadius, 0.0}});
  ASSERT_EQ(team.size(), 1u);
  const double ds = 2 * kRadius + cfg.margin;
  const BarrierTerms tt = barrierTerms(-other, Vector3(2, 0, 0), 2 * cfg.max_acceleration, ds, cfg.gamma);
  const BarrierTerms td = barrierTerms(-other, Vector3(2, 0, 0), cfg.max_acceleration, ds, cfg.gamma);
  const BarrierTerms ts = barrierTerms(-other, Vector3(1, 0, 0), cfg.max_acceleration, ds, cfg.gamma);
  EXPECT_TRUE(team[0].normal.isApprox(Vector3(1, 0, 0)));
  EXPECT_NEAR(team[0].bound, 0.5 * tt.b / 2.0, 1e-12);
  EXPECT_NEAR(dyn[0].bound, td.b / 2.0, 1e-12);
  EXPECT_NEAR(stat[0].bound, ts.b / 2.0, 1e-12);
  // A slower teammate (alpha_j = 1) leaves 2 / 3 of the row to the ego robot.
  const std::vector<HalfSpace> slow = filter.rows(ego, {{NeighbourKind::kTeammate, other, Vector3(-1, 0, 0), kRadius, 1.0}});
  const BarrierTerms tslow = barrierTerms(-other, Vector3(2, 0, 0), 3.0, ds, cfg.gamma);
  EXPECT_NEAR(slow[0].bound, (2.0 / 3.0) * tslow.b / 2.0, 1e-12);
}

TEST(SafetyBarrier, LeavesASafeDesiredAccelerationAloneAndClipsToTheBox) {
  const SafetyBarrierFilter filter{SbcConfig{}};
  const SbcEgo ego{Vector3::Zero(), Vector3::Zero(), kRadius};
  const SbcResult free = filter.filter(ego, Vector3(0.5, -1, 1.5), {});
  EXPECT_EQ(free.status, SbcStatus::kUnmodified);
  EXPECT_EQ(free.acceleration, Vector3(0.5, -1, 1.5));
  const SbcResult clipped = filter.filter(ego, Vector3(5, -1, -3), {});
  EXPECT_EQ(clipped.status, SbcStatus::kModified);
  EXPECT_TRUE(clipped.acceleration.isApprox(Vector3(2, -1, -2)));
}

TEST(SafetyBarrier, CoveringSpheresContainTheWholeBox) {
  EXPECT_EQ(coveringSpheres(Vector3::Zero(), Vector3::Constant(0.5)).size(), 1u);
  const std::vector<SbcNeighbour> pillar = coveringSpheres(Vector3(0, 0, 0), Vector3(0.4, 0.4, 4.0));
  ASSERT_EQ(pillar.size(), 10u);
  EXPECT_NEAR(pillar[0].radius, 0.5 * std::sqrt(0.48), 1e-12);
  const std::vector<SbcNeighbour> wall = coveringSpheres(Vector3(-5, 0, 0), Vector3(5, 0.01, 3), 0.1, 200);
  EXPECT_LE(wall.size(), 200u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& [lo, hi, spheres] : {std::make_tuple(Vector3(0, 0, 0), Vector3(0.4, 0.4, 4.0), pillar),
                                        std::make_tuple(Vector3(-5, 0, 0), Vector3(5, 0.01, 3), wall)}) {
    for (int trial = 0; trial < 500; ++trial) {
      const Vector3 p = lo + (hi - lo).cwiseProduct(Vector3(u(rng), u(rng), u(rng)));
      bool covered = false;
      for (const SbcNeighbour& s : spheres) {
        covered = covered || (p - s.position).norm() <= s.radius + 1e-12;
      }
      EXPECT_TRUE(covered);
    }
  }
}

TEST(SafetyBarrier, IgnoresNeighboursBeyondTheSensingRangeAndInvalidOnes) {
  SbcConfig cfg;
  cfg.sensing_range = 2.0;
  const SafetyBarrierFilter filter(cfg);
  SbcResult counts;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<HalfSpace> rows =
      filter.rows({Vector3::Zero(), Vector3::Zero(), kRadius},
                  {{NeighbourKind::kStaticObstacle, Vector3(3.0, 0, 0), Vector3::Zero(), kRadius, 0.0},
                   {NeighbourKind::kStaticObstacle, Vector3(1.0, 0, 0), Vector3::Zero(), kRadius, 0.0},
                   {NeighbourKind::kStaticObstacle, Vector3(nan, 0, 0), Vector3::Zero(), kRadius, 0.0},
                   {NeighbourKind::kTeammate, Vector3::Zero(), Vector3::Zero(), kRadius, 0.0}},
                  &counts);
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_EQ(counts.rows, 1);
  EXPECT_EQ(counts.ignored, 2);
}

TEST(SafetyBarrier, InfeasibleConstraintsGiveTheBrakingAction) {
  const SafetyBarrierFilter filter{SbcConfig{}};
  // 1 cm outside D_s, closing at 5 m/s: no |u|_inf <= 2 can keep h' >= -gamma h^3.
  const double ds = 2 * kRadius + 0.1;
  const SbcEgo ego{Vector3::Zero(), Vector3(5, 0.5, 0), kRadius};
  const SbcResult r = filter.filter(
      ego, Vector3(1, 0, 0), {{NeighbourKind::kStaticObstacle, Vector3(ds + 0.01, 0, 0), Vector3::Zero(), kRadius, 0.0}});
  EXPECT_EQ(r.status, SbcStatus::kBraking);
  EXPECT_FALSE(r.solver_failed);
  EXPECT_TRUE(r.acceleration.isApprox(-2.0 * ego.velocity.normalized()));
  EXPECT_LT(r.min_h, 0.0);
  const SbcResult packaged = [&] {
    SbcConfig cfg;
    cfg.solver = "mrnav_ipm";
    return SafetyBarrierFilter(cfg).filter(
        ego, Vector3(1, 0, 0), {{NeighbourKind::kStaticObstacle, Vector3(ds + 0.01, 0, 0), Vector3::Zero(), kRadius, 0.0}});
  }();
  EXPECT_EQ(packaged.status, SbcStatus::kBraking);
  EXPECT_TRUE(packaged.acceleration.isApprox(r.acceleration));
}

TEST(SafetyBarrier, NonFiniteEgoBrakesAndReportsAFailure) {
  const SafetyBarrierFilter filter{SbcConfig{}};
  const SbcResult r = filter.filter({Vector3::Zero(), Vector3(1, 0, 0), kRadius},
                                    Vector3(std::numeric_limits<double>::infinity(), 0, 0), {});
  EXPECT_EQ(r.status, SbcStatus::kBraking);
  EXPECT_TRUE(r.solver_failed);
  EXPECT_TRUE(r.acceleration.isApprox(Vector3(-2, 0, 0)));
}

TEST(SafetyBarrier, RejectsInvalidConfig) {
  SbcConfig cfg;
  cfg.gamma = 0.0;
  EXPECT_THROW(SafetyBarrierFilter{cfg}, core::ConfigError);
  cfg = SbcConfig{};
  cfg.solver = "cplex";
  EXPECT_THROW(SafetyBarrierFilter{cfg}, core::ConfigError);
}

TEST(SafetyBarrier, ActiveSetAgreesWithThePackagedQpSolver) {
  SbcConfig exact;
  SbcConfig packaged;
  packaged.solver = "mrnav_ipm";
  const SafetyBarrierFilter a(exact);
  const SafetyBarrierFilter b(packaged);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-4.0, 4.0);
  std::uniform_real_distribution<double> vel(-1.5, 1.5);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const SbcEgo ego{Vector3::Zero(), Vector3(vel(rng), vel(rng), vel(rng)), kRadius};
    std::vector<SbcNeighbour> n;
    for (int k = 0; k < 10; ++k) {
      Vector3 p(pos(rng), pos(rng), pos(rng));
      if (p.norm() < 1.0) {
        p = p.normalized() * 1.0;
      }
      n.push_back({static_cast<NeighbourKind>(k % 3), p, Vector3(vel(rng), vel(rng), vel(rng)), kRadius, 0.0});
    }
    const Vector3 desired(pos(rng), pos(rng), pos(rng));
    const SbcResult ra = a.filter(ego, desired, n);
    const SbcResult rb = b.filter(ego, desired, n);
    ASSERT_FALSE(ra.solver_failed);
    if (rb.solver_failed) {
      continue;
    }
    ASSERT_EQ(ra.status == SbcStatus::kBraking, rb.status == SbcStatus::kBraking) << "trial " << trial;
    EXPECT_LT((ra.acceleration - rb.acceleration).norm(), 1e-5) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 190);
}

TEST(SafetyBarrier, TwoRobotsSwappingHeadOnNeverViolateTheSafetyDistance) {
  for (const double offset : {0.0, 0.05, 0.3}) {
    std::vector<Body> team{{Vector3(-3, 0, 1), Vector3::Zero(), Vector3(3, offset, 1)},
                           {Vector3(3, offset, 1), Vector3::Zero(), Vector3(-3, 0, 1)}};
    const Extremes e = flyTeam(team, SbcConfig{}, 20.0, 1e-3);
    EXPECT_GE(e.min_gap, 0.0) << "offset " << offset;
    EXPECT_GE(e.min_h, -1e-6) << "offset " << offset;
    EXPECT_GT(e.modified, 100) << "offset " << offset;  // the filter did act
    if (offset > 0.0) {
      EXPECT_LT((team[0].p - team[0].goal).norm(), 0.3) << "offset " << offset;  // and they passed
    }
  }
}

TEST(SafetyBarrier, EightRobotsSwappingOnACircleNeverViolateTheSafetyDistance) {
  std::vector<Body> team;
  for (int i = 0; i < 8; ++i) {
    const double angle = 2.0 * 3.14159265358979 * i / 8.0;
    const Vector3 p(3 * std::cos(angle), 3 * std::sin(angle), 1.0);
    team.push_back({p, Vector3::Zero(), Vector3(-p.x(), -p.y(), 1.0)});
  }
  const Extremes e = flyTeam(team, SbcConfig{}, 15.0, 1e-3);
  EXPECT_GE(e.min_gap, 0.0);
  EXPECT_GE(e.min_h, -1e-6);
}

/// A robot pushed at an obstacle; returns the smallest |dp| - D_s.
double flyAtObstacle(const SbcNeighbour& obstacle, Body robot, double duration) {
  const SbcConfig cfg;
  const SafetyBarrierFilter filter(cfg);
  const double ds = kRadius + obstacle.radius + cfg.margin;
  double min_gap = std::numeric_limits<double>::infinity();
  SbcNeighbour o = obstacle;
  const double dt = 1e-3;
  for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
    const SbcResult r = filter.filter({robot.p, robot.v, kRadius}, towards(robot), {o});
    integrate(robot, r.acceleration, dt);
    if (o.kind == NeighbourKind::kDynamicObstacle) {
      o.position += o.velocity * dt;
    }
    min_gap = std::min(min_gap, (robot.p - o.position).norm() - ds);
  }
  return min_gap;
}

TEST(SafetyBarrier, RobotNeverEntersAStaticObstacle) {
  const SbcNeighbour pillar{NeighbourKind::kStaticObstacle, Vector3(0, 0, 1), Vector3::Zero(), 0.5, 0.0};
  for (const double offset : {0.0, 0.1, 0.6}) {
    Body robot{Vector3(-5, offset, 1), Vector3(1.5, 0, 0), Vector3(5, offset, 1)};
    EXPECT_GE(flyAtObstacle(pillar, robot, 15.0), 0.0) << "offset " << offset;
  }
}

TEST(SafetyBarrier, RobotEvadesADynamicObstacleWithConstantVelocity) {
  // The obstacle comes at a hovering robot at 1 m/s, and at a robot flying towards it.
  const SbcNeighbour ball{NeighbourKind::kDynamicObstacle, Vector3(6, 0.1, 1), Vector3(-1, 0, 0), 0.3, 0.0};
  EXPECT_GE(flyAtObstacle(ball, Body{Vector3(0, 0, 1), Vector3::Zero(), Vector3(0, 0, 1)}, 12.0), 0.0);
  EXPECT_GE(flyAtObstacle(ball, Body{Vector3(-2, 0, 1), Vector3(1, 0, 0), Vector3(8, 0, 1)}, 12.0), 0.0);
}

}  // namespace
}  // namespace mrnav::control
