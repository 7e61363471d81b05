// The face pruning of the BVC-family MPC (bindingFaces(), MpcProblem::skip_unreachable_faces):
// AsyncBVC's DSHT hyperplane trajectories, pruned on the reach box of every instant.
#include "planning/bvc/integrator_mpc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mrnav::planning::bvc {
namespace {

constexpr double kDt = 0.2;
constexpr double kSpeed = 2.0;
constexpr double kAccel = 5.0;

/// The AsyncBVC problem of Sec. 5.6.3: double integrator, 2 m/s and 5 m/s^2 per axis, with
/// the continuous constraints and face pruning on.
MpcProblem problemAt(const Vector3& p0, const Vector3& v0, int steps = 20) {
  MpcProblem p;
  p.steps = steps;
  p.initial_state = {p0, v0};
  p.goal = p0 + Vector3(10.0, 0.0, 0.0);
  p.goal_weights.assign(static_cast<std::size_t>(steps), 2.0);
  p.input_weights.assign(static_cast<std::size_t>(steps), 1.0);
  p.position_bounds = geometry::AlignedBox(Vector3(-15, -15, 0.4), Vector3(15, 15, 9.6));
  p.derivative_limits = {kSpeed, kAccel};
  p.continuous_constraints = true;
  p.skip_unreachable_faces = true;
  return p;
}

/// The box bindingFaces() prunes instant q on (without the 1 mm slack, i.e. slightly smaller).
geometry::AlignedBox reachBox(const MpcProblem& p, int q) {
  const double reach = kSpeed * q * kDt / kFirstStepSamples;
  const Vector3& p0 = p.initial_state.front();
  const Vector3 lo = (p0.array() - reach).matrix().cwiseMax(p.position_bounds.min());
  const Vector3 hi = (p0.array() + reach).matrix().cwiseMin(p.position_bounds.max());
  return geometry::AlignedBox(lo, hi);
}

bool contains(const std::vector<std::size_t>& v, std::size_t i) {
  return std::find(v.begin(), v.end(), i) != v.end();
}

TEST(BvcFacePruning, DropsFarParallelAndDuplicateFacesAndKeepsTheBindingOne) {
  MpcProblem p = problemAt(Vector3(0, 0, 5), Vector3::Zero(), 5);  // reach up to 2 m at 1 s
  const Vector3 x(1, 0, 0);
  p.cell = {
      geometry::Hyperplane(x, -3.0),   // 0: x <= 3, beyond every reach box
      geometry::Hyperplane(x, -1.0),   // 1: x <= 1, binds once the reach exceeds 1 m
      geometry::Hyperplane(x, -1.5),   // 2: x <= 1.5, implied by face 1
      geometry::Hyperplane(x, -1.0),   // 3: a copy of face 1
      geometry::Hyperplane(Vector3(std::cos(0.3), std::sin(0.3), 0.0), -1.0),  // 4: tilted
  };
  const auto binding = bindingFaces(p, kDt);
  ASSERT_EQ(binding.size(), static_cast<std::size_t>(kFirstStepSamples * p.steps + 1));
  EXPECT_EQ(binding[0].size(), p.cell.size());  // x_0 itself: every face
  for (int q = 1; q <= kFirstStepSamples * p.steps; ++q) {
    const auto& kept = binding[static_cast<std::size_t>(q)];
    const double reach = kSpeed * q * kDt / kFirstStepSamples;
    SCOPED_TRACE(q);
    // Of x <= 1, 1.5, 3 and the copy only face 1 can remain, and the tilted face.
    for (std::size_t f : kept) {
      EXPECT_TRUE(f == 1 || f == 4) << f;
    }
    if (reach > 1.01) {
      EXPECT_TRUE(contains(kept, 1));
    }
  }
  // The first instants' boxes (0.1 m) lie behind every face.
  EXPECT_TRUE(binding[1].empty());
  // On the 2 m box both face 1 and the tilted face bind (at y = 2 the tilted one allows only
  // x <= 0.43, at y = -2 x <= 1.67, where face 1 is the tighter).
  EXPECT_EQ(binding.back(), (std::vector<std::size_t>{1, 4}));
}

TEST(BvcFacePruning, WithoutTheOptionEveryFaceAtEveryInstant) {
  MpcProblem p = problemAt(Vector3(0, 0, 5), Vector3::Zero(), 4);
  p.skip_unreachable_faces = false;
  p.cell = {geometry::Hyperplane(Vector3(1, 0, 0), -100.0),
            geometry::Hyperplane(Vector3(1, 0, 0), -100.0)};
  for (const auto& kept : bindingFaces(p, kDt)) {
    EXPECT_EQ(kept, (std::vector<std::size_t>{0, 1}));
  }
  p.derivative_limits.clear();
  EXPECT_THROW((void)bindingFaces(p, kDt), std::invalid_argument);
}

/// Planes like a DSHT hyperplane trajectory: runs of slowly turning Voronoi planes of a
/// teammate moving around the ego robot, some duplicated, some far away.
std::vector<geometry::Hyperplane> planeTrajectories(std::mt19937& rng, const Vector3& ego) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<geometry::Hyperplane> planes;
  const int teammates = 1 + static_cast<int>(rng() % 3);
  for (int j = 0; j < teammates; ++j) {
    Vector3 mate = ego + Vector3(u(rng), u(rng), 0.3 * u(rng)).normalized() * (1.0 + 4.0 * std::abs(u(rng)));
    const Vector3 step = 0.05 * Vector3(u(rng), u(rng), 0.2 * u(rng));
    const int frames = 20 + static_cast<int>(rng() % 200);
    for (int f = 0; f < frames; ++f) {
      mate += step;
      const Vector3 mid = 0.5 * (ego + mate);
      const Vector3 n = (mate - ego).normalized();
      // Buffered by the 0.4 m sphere, as AsyncBVC does.
      planes.emplace_back(n, -n.dot(mid) + 0.4);
      if (rng() % 10 == 0) {
        planes.push_back(planes.back());
      }
    }
  }
  return planes;
}

/// Probe points of a box: corners, uniform samples, and points pushed onto each plane of
/// `on` (clamped into the box), where a wrongly dropped plane would be violated first.
std::vector<Vector3> probes(std::mt19937& rng, const geometry::AlignedBox& box,
                            const std::vector<geometry::Hyperplane>& on) {
  std::vector<Vector3> out;
  for (const Vector3& c : box.vertices()) {
    out.push_back(c);
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    out.push_back(box.min() + (box.max() - box.min()).cwiseProduct(Vector3(u(rng), u(rng), u(rng))));
  }
  const std::size_t uniform = out.size();
  for (const auto& h : on) {
    for (std::size_t i = 8; i < uniform; i += 20) {
      const Vector3 x = out[i] - h.signedDistance(out[i]) * h.normal();
      out.push_back(x.cwiseMax(box.min()).cwiseMin(box.max()));
    }
  }
  return out;
}

bool satisfiesAll(const std::vector<geometry::Hyperplane>& cell,
                  const std::vector<std::size_t>& which, const Vector3& x, double tol) {
  return std::all_of(which.begin(), which.end(),
                     [&](std::size_t f) { return cell[f].signedDistance(x) <= tol; });
}

TEST(BvcFacePruning, RandomPlaneTrajectoriesLoseNoPointOfTheReachBox) {
  std::mt19937 rng(5162);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int pruned = 0;
  int total = 0;
  int caught = 0;
  int controls = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Vector3 p0(3.0 * u(rng), 3.0 * u(rng), 5.0 + 4.0 * u(rng));
    MpcProblem p = problemAt(p0, Vector3(u(rng), u(rng), u(rng)), 20);
    p.cell = planeTrajectories(rng, p0);
    std::vector<std::size_t> all(p.cell.size());
    for (std::size_t f = 0; f < all.size(); ++f) {
      all[f] = f;
    }
    const auto binding = bindingFaces(p, kDt);
    for (int q : {1, 3, 4, 10, 27, 56, 79, 80}) {
      const auto& kept = binding[static_cast<std::size_t>(q)];
      ASSERT_TRUE(std::is_sorted(kept.begin(), kept.end()));
      // Nested: an instant keeps no face the next instant dropped.
      if (q < 80) {
        for (std::size_t f : kept) {
          ASSERT_TRUE(contains(binding[static_cast<std::size_t>(q + 1)], f));
        }
      }
      total += static_cast<int>(p.cell.size());
      pruned += static_cast<int>(p.cell.size() - kept.size());
      std::vector<geometry::Hyperplane> kept_planes;
      for (std::size_t f : kept) {
        kept_planes.push_back(p.cell[f]);
      }
      const geometry::AlignedBox box = reachBox(p, q);
      const std::vector<Vector3> points = probes(rng, box, kept_planes);
      for (const Vector3& x : points) {
        if (satisfiesAll(p.cell, kept, x, 0.0)) {
          ASSERT_TRUE(satisfiesAll(p.cell, all, x, 1e-9))
              << "trial " << trial << " instant " << q << ": a pruned face is violated";
        }
      }
      // Control: without the kept face that matters most, the same probes find a violation.
      if (!kept.empty()) {
        std::vector<std::size_t> wrong(kept.begin() + 1, kept.end());
        ++controls;
        caught += std::any_of(points.begin(), points.end(), [&](const Vector3& x) {
          return satisfiesAll(p.cell, wrong, x, 0.0) && !satisfiesAll(p.cell, all, x, 1e-9);
        });
      }
    }
  }
  EXPECT_GT(pruned, total / 2) << "the test cases prune little";
  EXPECT_GT(controls, 100);
  EXPECT_GT(caught, controls / 2) << "the probes would not see a wrongly dropped face";
}

TEST(BvcFacePruning, PrunedQpHasTheSameSolutionWithFarFewerRows) {
  // A robot heading for a plane trajectory in front of it (the planes of a teammate passing
  // across its way), plus far planes and copies.
  std::mt19937 rng(77);
  const Vector3 p0(0, 0, 5);
  MpcProblem pruned = problemAt(p0, Vector3(1.5, 0, 0), 20);
  for (int f = 0; f < 300; ++f) {
    const double a = 0.002 * f;
    const Vector3 n(std::cos(a), std::sin(a), 0.0);
    pruned.cell.emplace_back(n, -2.5 - 0.01 * (f % 7));  // near-parallel, about 2.5 m ahead
    pruned.cell.emplace_back(-n, -20.0);                  // far behind
  }
  pruned.cell.push_back(pruned.cell.front());
  MpcProblem full = pruned;
  full.skip_unreachable_faces = false;
  const auto solver = qp::makeSolver();
  const IntegratorChain chain = IntegratorChain::forContinuity(1, kDt);
  const MpcSolution a = solveMpc(chain, pruned, *solver);
  const MpcSolution b = solveMpc(chain, full, *solver);
  ASSERT_EQ(a.status, MpcStatus::kSolved) << a.message;
  ASSERT_EQ(b.status, MpcStatus::kSolved) << b.message;
  EXPECT_LT(a.num_constraints * 4, b.num_constraints);  // 601 faces -> at most 216 per instant
  // The plan presses against the planes: they bind, and the optimum is the same.
  double closest = -1e9;
  for (std::size_t k = 0; k < a.states.size(); ++k) {
    EXPECT_LT((a.states[k][0] - b.states[k][0]).norm(), 1e-4) << "step " << k;
    for (const auto& h : full.cell) {
      EXPECT_LE(h.signedDistance(a.states[k][0]), 1e-5);
      closest = std::max(closest, h.signedDistance(a.states[k][0]));
    }
  }
  EXPECT_GT(closest, -1e-3);
}

}  // namespace
}  // namespace mrnav::planning::bvc
