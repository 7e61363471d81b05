#include "planning/teammate_plane_pruning.hpp"

#include "collision/separating_hyperplane.hpp"
#include "planning/rlss/discrete_search.hpp"
#include "planning/rlss/trajectory_optimization.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;
using geometry::Hyperplane;

/// Largest violation, over `points` in the region that satisfy every kept plane, of any input
/// plane; 0 when pruning lost nothing on those points.
double worstLoss(const std::vector<Hyperplane>& planes, const std::vector<std::size_t>& kept,
                 const std::vector<Vector3>& points) {
  double worst = 0.0;
  for (const Vector3& x : points) {
    const bool feasible = std::all_of(kept.begin(), kept.end(), [&](std::size_t k) {
      return planes[k].signedDistance(x) <= 0.0;
    });
    if (!feasible) {
      continue;
    }
    for (const Hyperplane& h : planes) {
      worst = std::max(worst, h.signedDistance(x));
    }
  }
  return worst;
}

/// Points of the region: uniform ones, its corners, and points on each kept plane's boundary
/// (the candidates where a wrongly dropped plane is violated first), clamped to the region.
std::vector<Vector3> probePoints(const std::vector<Hyperplane>& planes,
                                 const std::vector<std::size_t>& kept, const AlignedBox& region,
                                 std::mt19937_64& rng, int uniform) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto sample = [&] {
    Vector3 x;
    for (int a = 0; a < 3; ++a) {
      x[a] = region.min()[a] + u(rng) * (region.max()[a] - region.min()[a]);
    }
    return x;
  };
  std::vector<Vector3> points;
  for (const Vector3& v : region.vertices()) {
    points.push_back(v);
  }
  for (int k = 0; k < uniform; ++k) {
    points.push_back(sample());
  }
  for (const std::size_t k : kept) {
    for (int m = 0; m < 200; ++m) {
      const Vector3 y = sample();
      // Just inside the boundary (the check uses <= 0 on kept planes).
      const Vector3 on = y - (planes[k].signedDistance(y) + 1e-12) * planes[k].normal();
      points.push_back(on.cwiseMax(region.min()).cwiseMin(region.max()));
    }
  }
  return points;
}

/// Random planes like a DSHT active set seen from one piece: a few teammates, each with a run
/// of slowly turning and shifting planes, exact duplicates, and far planes.
std::vector<Hyperplane> randomPlanes(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Hyperplane> planes;
  const int teammates = 1 + static_cast<int>(rng() % 5);
  for (int t = 0; t < teammates; ++t) {
    Vector3 n(g(rng), g(rng), 0.3 * g(rng));
    double offset = 3.0 * u(rng) - 1.0;
    const int samples = 1 + static_cast<int>(rng() % 40);
    for (int s = 0; s < samples; ++s) {
      planes.emplace_back(n, offset);
      if (rng() % 8 == 0) {
        planes.emplace_back(n, offset);  // an identical sample
      }
      n += 0.05 * Vector3(g(rng), g(rng), 0.2 * g(rng));
      offset += 0.05 * u(rng);
    }
  }
  return planes;
}

TEST(RlssTeammatePlanePruning, DropsContainedPlanesAndKeepsCuttingOnes) {
  const AlignedBox region(Vector3(-1, -1, -1), Vector3(1, 1, 1));
  const std::vector<Hyperplane> planes{
      Hyperplane(Vector3::UnitX(), -2.0),   // x <= 2: contains the region
      Hyperplane(Vector3::UnitX(), -0.5),   // x <= 0.5: cuts it
      Hyperplane(-Vector3::UnitY(), -1.0),  // y >= -1: touches the region's face, contained
  };
  PlanePruning out;
  prunePlanes(planes, region, out);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{1, 2}));  // touching is kept (rounding margin)
  EXPECT_EQ(out.dropped, (std::vector<std::size_t>{0}));
  EXPECT_EQ(out.contained, 1);
  EXPECT_EQ(out.implied, 0);
}

TEST(RlssTeammatePlanePruning, KeepsTheTighterOfParallelPlanesAndOneOfIdenticalOnes) {
  const AlignedBox region(Vector3(-1, -1, -1), Vector3(1, 1, 1));
  const Hyperplane loose(Vector3(1, 1, 0), -0.2);
  const Hyperplane tight(Vector3(1, 1, 0), 0.3);
  PlanePruning out;
  prunePlanes({loose, tight, tight, loose}, region, out);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{1}));
  EXPECT_EQ(out.implied, 3);
}

TEST(RlssTeammatePlanePruning, DropsANearlyParallelPlaneOnlyWhenTheRegionMakesItRedundant) {
  // y <= 0 and a plane tilted by 0.1 rad through (0, 0.5): on a box of half width 1 it is
  // implied by y <= 0 (at |x| <= 1 the tilted plane lies at y >= 0.4); on a box of half width
  // 10 it is not (it crosses y = 0 at x = -5).
  const Hyperplane base(Vector3::UnitY(), 0.0);
  const Vector3 n(std::sin(0.1), std::cos(0.1), 0.0);
  const Hyperplane tilted = Hyperplane::throughPoint(n, Vector3(0, 0.5, 0));
  PlanePruning out;
  prunePlanes({base, tilted}, AlignedBox(Vector3(-1, -1, -1), Vector3(1, 1, 1)), out);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{0}));
  prunePlanes({tilted, base}, AlignedBox(Vector3(-1, -1, -1), Vector3(1, 1, 1)), out);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{1}));  // the later tighter plane replaces it
  prunePlanes({base, tilted}, AlignedBox(Vector3(-10, -10, -1), Vector3(10, 10, 1)), out);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{0, 1}));
}

TEST(RlssTeammatePlanePruning, NeverDropsAPlaneThatAFeasibleRegionPointViolates) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlanePruning out;
  int dropped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 c(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const Vector3 half(0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)));
    const AlignedBox region(c - half, c + half);
    const std::vector<Hyperplane> planes = randomPlanes(rng);
    prunePlanes(planes, region, out);
    ASSERT_EQ(out.kept.size() + out.dropped.size(), planes.size());
    ASSERT_EQ(static_cast<int>(out.dropped.size()), out.contained + out.implied);
    dropped += static_cast<int>(out.dropped.size());
    const std::vector<Vector3> points = probePoints(planes, out.kept, region, rng, 2000);
    ASSERT_LE(worstLoss(planes, out.kept, points), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(dropped, 1000);  // the pruning does something on these inputs
}

TEST(RlssTeammatePlanePruning, TheLossCheckCatchesAWronglyDroppedPlane) {
  // Not vacuous: dropping a kept plane (the last one) is detected on the same probes whenever
  // the probes find a point it alone excludes.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlanePruning out;
  int caught = 0;
  int tried = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const AlignedBox region(Vector3(-1, -1, -1), Vector3(1, 1, 1));
    const std::vector<Hyperplane> planes = randomPlanes(rng);
    prunePlanes(planes, region, out);
    if (out.kept.size() < 2) {
      continue;
    }
    ++tried;
    std::vector<std::size_t> wrong = out.kept;
    wrong.pop_back();
    const std::vector<Vector3> points = probePoints(planes, wrong, region, rng, 2000);
    caught += worstLoss(planes, wrong, points) > 1e-9 ? 1 : 0;
  }
  // A kept plane is not always needed (several kept planes together may imply it, or the
  // region within the others may be empty), so not every removal loses something; with this
  // seed 25 of 74 do, and each is caught.
  ASSERT_GT(tried, 50);
  EXPECT_GE(caught, 20);
}

/// A straight path along x at 2 m height, far and near teammate planes.
struct PruningWorld {
  DiscretePath path;
  std::vector<Vector3> state{Vector3(0, 0, 2), Vector3(1, 0, 0)};
  std::vector<TeammateConstraint> planes;
  AlignedBox shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));

  PruningWorld() {
    path.endpoints = {Vector3(0, 0, 2), Vector3(1, 0, 2), Vector3(2, 0, 2)};
    path.durations = {1.0, 1.0};
    // A teammate 10 m away along +y: 30 samples moving slowly, all far from the reach.
    for (int k = 0; k < 30; ++k) {
      planes.push_back({RobotId{1}, Hyperplane(Vector3(0.01 * k, 1, 0), -10.0 + 0.01 * k)});
    }
    // A teammate ahead at x = 3: its planes cut the second piece's reach; a duplicate.
    planes.push_back({RobotId{2}, Hyperplane(Vector3::UnitX(), -2.6)});
    planes.push_back({RobotId{2}, Hyperplane(Vector3::UnitX(), -2.6)});
    planes.push_back({RobotId{2}, Hyperplane(Vector3::UnitX(), -2.7)});
  }
  OptimizationInput input(double max_speed) const {
    OptimizationInput in;
    in.path = &path;
    in.state = state;
    in.shape = shape;
    in.workspace = AlignedBox(Vector3(-20, -20, 0), Vector3(20, 20, 5));
    in.teammate_constraints = &planes;
    in.max_speed = max_speed;
    return in;
  }
};

TEST(RlssTeammatePlanePruning, OptimizerBoxesPrunedPiecesAndVerifiesEveryPlane) {
  const PruningWorld w;
  TrajectoryOptimizer pruned(RlssConfig{}, 1, 4.0);
  const ConstraintReport report = pruned.setConstraints(w.input(1.0));
  ASSERT_TRUE(report.ok()) << report.message;
  EXPECT_EQ(report.robot_planes, 33);
  ASSERT_EQ(pruned.pieces(), 2u);
  // Piece 1 reaches x in [-1, 2] (the path from p to its end at x = 1, plus 1 m/s * 1 s):
  // every plane contains it. Piece 2 reaches x in [-1, 3]: the far planes contain it, x <= 2.6
  // (2.5 buffered) cuts it and implies the duplicate and x <= 2.7.
  EXPECT_TRUE(pruned.constraints()[0].empty());
  EXPECT_EQ(pruned.prunedConstraints()[0].size(), 33u);
  ASSERT_EQ(pruned.constraints()[1].size(), 1u);
  EXPECT_EQ(pruned.constraints()[1][0].plane,
            collision::shiftByShape(Hyperplane(Vector3::UnitX(), -2.6), w.shape));
  EXPECT_EQ(pruned.prunedConstraints()[1].size(), 32u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(pruned.pieceBounds()[i].max().x(), static_cast<double>(i) + 2.0 + 1e-12);
    EXPECT_GE(pruned.pieceBounds()[i].min().x(), -1.0 - 1e-12);  // the path box from p
  }
  EXPECT_EQ(report.pruned_robot_planes, 65);
  const OptimizationResult solved = pruned.solve(w.path.durations);
  ASSERT_TRUE(solved.ok()) << solved.message;

  // Without a speed limit nothing is pruned; the trajectories satisfy the same planes.
  TrajectoryOptimizer full(RlssConfig{}, 1, 4.0);
  ASSERT_TRUE(full.setConstraints(w.input(0.0)).ok());
  EXPECT_EQ(full.constraints()[0].size(), 33u);
  EXPECT_TRUE(full.prunedConstraints()[0].empty());
  const OptimizationResult reference = full.solve(w.path.durations);
  ASSERT_TRUE(reference.ok()) << reference.message;
  for (const OptimizationResult* r : {&solved, &reference}) {
    for (std::size_t i = 0; i < r->trajectory.size(); ++i) {
      for (const Vector3& cp : r->trajectory.piece(i).controlPoints()) {
        for (const TeammateConstraint& c : w.planes) {
          EXPECT_LE(collision::shiftByShape(c.plane, w.shape).signedDistance(cp), 1e-6);
        }
      }
    }
  }
}

TEST(RlssTeammatePlanePruning, AFailedSolveWidensTheRegionUntilThePlanFits) {
  // A teammate plane at x <= 0.5 holds the plan back: the second piece must park near x = 0.4,
  // outside its segment's region (x in [0.8, 2.2] at 0.2 m/s * 1 s), but inside the path's.
  PruningWorld w;
  w.state[1] = Vector3(0.1, 0, 0);
  w.planes.push_back({RobotId{3}, Hyperplane(Vector3::UnitX(), -0.5)});
  TrajectoryOptimizer opt(RlssConfig{}, 1, 4.0);
  const ConstraintReport report = opt.setConstraints(w.input(0.2));
  ASSERT_TRUE(report.ok()) << report.message;
  EXPECT_EQ(opt.pruningRegion(), PruningRegion::kSegment);
  EXPECT_GT(report.pruned_robot_planes, 0);
  const OptimizationResult solved = opt.solve(w.path.durations);
  ASSERT_TRUE(solved.ok()) << solved.message;
  EXPECT_EQ(opt.pruningRegion(), PruningRegion::kPath);
  EXPECT_EQ(opt.pruningWidenings(), 1);
  for (std::size_t i = 0; i < solved.trajectory.size(); ++i) {
    for (const Vector3& cp : solved.trajectory.piece(i).controlPoints()) {
      for (const TeammateConstraint& c : w.planes) {
        EXPECT_LE(collision::shiftByShape(c.plane, w.shape).signedDistance(cp), 1e-6);
      }
    }
  }
  // A start beyond a plane is infeasible on every region: no widening.
  PruningWorld beyond;
  beyond.planes.push_back({RobotId{3}, Hyperplane(Vector3::UnitX(), 0.5)});  // x <= -0.5
  TrajectoryOptimizer blocked(RlssConfig{}, 1, 4.0);
  ASSERT_TRUE(blocked.setConstraints(beyond.input(0.2)).ok());
  EXPECT_FALSE(blocked.solve(beyond.path.durations).ok());
  EXPECT_EQ(blocked.pruningWidenings(), 0);
}

TEST(RlssTeammatePlanePruning, PruningIsOffWhenConfiguredOff) {
  const PruningWorld w;
  RlssConfig config;
  config.prune_teammate_planes = false;
  TrajectoryOptimizer opt(config, 1, 4.0);
  const ConstraintReport report = opt.setConstraints(w.input(1.0));
  ASSERT_TRUE(report.ok()) << report.message;
  EXPECT_EQ(report.pruned_robot_planes, 0);
  EXPECT_EQ(opt.constraints()[1].size(), 33u);
  EXPECT_EQ(opt.pieceBounds()[1], opt.positionBounds());
}

}  // namespace
}  // namespace mrnav::planning::rlss
