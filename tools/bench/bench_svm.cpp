// Separating-hyperplane kernel benchmark: the exact GJK-based hard-margin SVM (Sec. 3.1.1) against
// the same SVM solved as the (d+1)-variable QP with the qp library's default backend, on one
// fixed pool of robot-box vs swept-box pairs (RLSS robot-obstacle constraints, Sec. 4.5.3.1).

#include "collision/intersection.hpp"
#include "collision/separating_hyperplane.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"
#include "qp/qp.hpp"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <limits>
#include <random>
#include <vector>

namespace {

using mrnav::Points;
using mrnav::Vector3;
using mrnav::geometry::AlignedBox;
using mrnav::geometry::ConvexPolytope;
namespace collision = mrnav::collision;
namespace qp = mrnav::qp;

struct SvmPair {
  AlignedBox box;        // 0.2 m cube (8 vertices)
  ConvexPolytope swept;  // 0.2 m cube swept over 0.5-1 m (16 vertices)
};

// 256 separated pairs in a 10 m workspace, seed 2024: a 0.2 m cube and a 0.2 m cube swept over
// 0.5-1 m in a random direction, starting 0.3-1 m away; pairs closer than 1 cm are redrawn.
const std::vector<SvmPair>& pairPool() {
  static const std::vector<SvmPair> pool = [] {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    const auto direction = [&] {
      return Vector3(normal(rng), normal(rng), normal(rng)).normalized();
    };
    const AlignedBox cube = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
    std::vector<SvmPair> out;
    while (out.size() < 256) {
      const Vector3 center(10.0 * unit(rng), 10.0 * unit(rng), 10.0 * unit(rng));
      const Vector3 from = center + (0.3 + 0.7 * unit(rng)) * direction();
      const Vector3 to = from + (0.5 + 0.5 * unit(rng)) * direction();
      SvmPair pair{cube.translated(center), mrnav::geometry::sweep(cube, from, to)};
      if (pair.swept.vertices().size() != 16 || collision::intersects(pair.box, pair.swept, 0.01)) {
        continue;
      }
      out.push_back(std::move(pair));
    }
    return out;
  }();
  return pool;
}

void BM_SvmBoxVsSweptBox(benchmark::State& state) {
  const std::vector<SvmPair>& pool = pairPool();
  std::size_t k = 0;
  for (auto _ : state) {
    const SvmPair& pair = pool[k];
    collision::Separation s = collision::svm(pair.box, pair.swept);
    benchmark::DoNotOptimize(s);
    k = (k + 1) % pool.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SvmBoxVsSweptBox);

// The SVM QP of Sec. 3.1.1 as a planner would build it: min |n|^2 s.t. n.x + a <= -1 on the box
// corners and >= 1 on the swept vertices, in world coordinates.
qp::Problem svmProblem(const SvmPair& pair) {
  const double inf = std::numeric_limits<double>::infinity();
  qp::ProblemBuilder builder(4);
  for (int k = 0; k < 3; ++k) {
    builder.addHessian(k, k, 2.0);
  }
  for (const Vector3& x : pair.box.vertices()) {
    builder.addRow({0, 1, 2, 3}, {x.x(), x.y(), x.z(), 1.0}, -inf, -1.0);
  }
  for (const Vector3& x : pair.swept.vertices()) {
    builder.addRow({0, 1, 2, 3}, {x.x(), x.y(), x.z(), 1.0}, 1.0, inf);
  }
  return builder.build();
}

void BM_SvmViaQp(benchmark::State& state) {
  const std::vector<SvmPair>& pool = pairPool();
  const auto solver = qp::makeSolver();
  std::size_t k = 0;
  std::int64_t not_optimal = 0;
  for (auto _ : state) {
    const qp::Result result = solver->solve(svmProblem(pool[k]));
    not_optimal += result.status == qp::Status::kOptimal ? 0 : 1;
    benchmark::DoNotOptimize(result.solution.data());
    k = (k + 1) % pool.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(qp::toString(solver->settings().backend));
  state.counters["not_optimal"] = benchmark::Counter(static_cast<double>(not_optimal) /
                                                     static_cast<double>(state.iterations()));
}
BENCHMARK(BM_SvmViaQp);

// Exact face contact of a grid cell and a swept cell: the penetration path (hull of the 8 x 16
// Minkowski-difference points) that yields the contact plane.
void BM_SvmExactContact(benchmark::State& state) {
  const AlignedBox cell(Vector3::Zero(), Vector3::Constant(0.2));
  const ConvexPolytope swept =
      mrnav::geometry::sweep(cell, Vector3(0.2, 0.0, 0.0), Vector3(0.2, 0.6, 0.3));
  for (auto _ : state) {
    collision::Separation s = collision::svm(cell, swept);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SvmExactContact);

// Closed intersection test (validity checks, collision accounting) on the same pool.
void BM_IntersectsBoxVsSweptBox(benchmark::State& state) {
  const std::vector<SvmPair>& pool = pairPool();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(collision::intersects(pool[k].box, pool[k].swept));
    k = (k + 1) % pool.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IntersectsBoxVsSweptBox);

}  // namespace
