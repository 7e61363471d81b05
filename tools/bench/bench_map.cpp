// Map query benchmarks: obstacle queries in the Sec. 4.6 forest (rho = 0.1, 0.5 m octree
// resolution, 50 x 50 x 5 m workspace), the broadphase and narrowphase of RLSS discrete search
// and constraint generation.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "map/generators.hpp"
#include "map/obstacle_map.hpp"

namespace {

using mrnav::Points;
using mrnav::Vector3;
using mrnav::geometry::AlignedBox;
using mrnav::geometry::ConvexPolytope;
namespace map = mrnav::map;

constexpr std::size_t kPoolSize = 4096;
constexpr std::uint64_t kMapSeed = 1;
constexpr std::uint64_t kQuerySeed = 2;

/// The forest of Sec. 4.6 spread over the whole workspace (forest_radius 0).
const map::ObstacleMap& forest() {
  static const map::ObstacleMap instance = [] {
    map::ForestConfig config;
    config.forest_radius = 0.0;
    config.density = 0.1;
    config.resolution = 0.5;
    return map::generateForest(config, kMapSeed);
  }();
  return instance;
}

Vector3 randomPoint(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-25.0, 25.0);
  std::uniform_real_distribution<double> z(0.0, 5.0);
  return Vector3(xy(rng), xy(rng), z(rng));
}

/// Axis-aligned query boxes of edge `edge` [m] at random positions in the workspace.
std::vector<AlignedBox> boxPool(double edge) {
  std::mt19937_64 rng(kQuerySeed);
  std::vector<AlignedBox> pool;
  for (std::size_t i = 0; i < kPoolSize; ++i) {
    pool.push_back(AlignedBox::fromCenterSize(randomPoint(rng), Vector3::Constant(edge)));
  }
  return pool;
}

/// Sec. 4.6 robot (0.2 m cube) swept along a random 0.77 m search step (step size sigma).
std::vector<ConvexPolytope> sweepPool() {
  std::mt19937_64 rng(kQuerySeed);
  std::normal_distribution<double> normal;
  const AlignedBox robot = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  std::vector<ConvexPolytope> pool;
  for (std::size_t i = 0; i < kPoolSize; ++i) {
    const Vector3 a = randomPoint(rng);
    const Vector3 b = a + 0.77 * Vector3(normal(rng), normal(rng), normal(rng)).normalized();
    pool.push_back(mrnav::geometry::sweep(robot, a, b));
  }
  return pool;
}

// Args: query box edge in cm.
void BM_MapBoxQuery(benchmark::State& state) {
  const map::ObstacleMap& obstacles = forest();
  const auto pool = boxPool(static_cast<double>(state.range(0)) / 100.0);
  std::vector<map::ObstacleBox> out;
  std::size_t i = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    out.clear();
    obstacles.boxesIntersecting(pool[i], out);
    benchmark::DoNotOptimize(out.data());
    found += out.size();
    i = (i + 1) % kPoolSize;
  }
  state.counters["boxes_per_query"] =
      benchmark::Counter(static_cast<double>(found) / static_cast<double>(state.iterations()));
  state.counters["map_boxes"] = static_cast<double>(obstacles.size());
}
BENCHMARK(BM_MapBoxQuery)->Arg(100)->Arg(300);

void BM_MapAnyIntersecting(benchmark::State& state) {
  const map::ObstacleMap& obstacles = forest();
  const auto pool = boxPool(1.0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(obstacles.anyIntersecting(pool[i]));
    i = (i + 1) % kPoolSize;
  }
}
BENCHMARK(BM_MapAnyIntersecting);

// Args: obstacle check distance in cm (Sec. 4.6.2 uses 1.0 m).
void BM_MapNearQuery(benchmark::State& state) {
  const map::ObstacleMap& obstacles = forest();
  const auto pool = sweepPool();
  const double distance = static_cast<double>(state.range(0)) / 100.0;
  std::vector<map::ObstacleBox> out;
  std::size_t i = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    out.clear();
    obstacles.boxesNear(pool[i], distance, out);
    benchmark::DoNotOptimize(out.data());
    found += out.size();
    i = (i + 1) % kPoolSize;
  }
  state.counters["boxes_per_query"] =
      benchmark::Counter(static_cast<double>(found) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_MapNearQuery)->Arg(100)->Arg(200);

}  // namespace
