// Sensing-imperfection operations of Sec. 6.4.1.1.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>

#include "map/generators.hpp"
#include "map/obstacle_map.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;
using VoxelIndex = std::tuple<long, long, long>;

VoxelIndex indexOf(const ObstacleBox& b, double resolution) {
  const Vector3 c = b.box.center() / resolution;
  return {std::lround(std::floor(c.x())), std::lround(std::floor(c.y())),
          std::lround(std::floor(c.z()))};
}

std::map<VoxelIndex, double> voxelsOf(const ObstacleMap& map) {
  std::map<VoxelIndex, double> out;
  map.forEachBox(
      [&](const ObstacleBox& b) { out[indexOf(b, map.resolution())] = b.existence_probability; });
  return out;
}

/// Isolated voxels 3 voxels apart: their 26-neighbourhoods are disjoint.
ObstacleMap isolatedVoxels(double probability, int nx = 20, int ny = 20, int nz = 5) {
  ObstacleMap map(0.5);
  std::vector<ObstacleBox> boxes;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vector3 lo(1.5 * i, 1.5 * j, 1.5 * k);
        boxes.push_back(ObstacleBox{AlignedBox(lo, lo + Vector3::Constant(0.5)), probability});
      }
    }
  }
  map.addBoxes(boxes);
  return map;
}

TEST(SensingOps, IncreaseUncertaintyMovesProbabilitiesTowardOneHalf) {
  ObstacleMap map = isolatedVoxels(1.0);
  const ObstacleMap before = map;
  std::mt19937_64 rng(1);
  map.increaseUncertainty(rng);
  ASSERT_EQ(map.size(), before.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    EXPECT_EQ(map.boxes()[i].box, before.boxes()[i].box);
    const double p = map.boxes()[i].existence_probability;
    EXPECT_GT(p, 0.5);
    EXPECT_LE(p, 1.0);
    sum += p;
  }
  // Uniform on (0.5, 1]: mean 0.75, standard error 0.144 / sqrt(2000) = 0.0032.
  EXPECT_NEAR(sum / static_cast<double>(map.size()), 0.75, 0.015);
}

TEST(SensingOps, IncreaseUncertaintyNeverRaisesAProbability) {
  ObstacleMap map = isolatedVoxels(0.8);
  std::mt19937_64 rng(2);
  map.increaseUncertainty(rng);
  map.increaseUncertainty(rng);
  for (const ObstacleBox& b : map.boxes()) {
    EXPECT_GT(b.existence_probability, 0.5);
    EXPECT_LE(b.existence_probability, 0.8 + 1e-6);
  }
}

TEST(SensingOps, LeakAddsAboutPLeakTimesTheObstacleCount) {
  for (const double p : {0.2, 0.5}) {
    ObstacleMap map = isolatedVoxels(0.9);
    const auto before = voxelsOf(map);
    std::mt19937_64 rng(3);
    map.leakObstacles(p, rng);
    const auto after = voxelsOf(map);
    const double n = static_cast<double>(before.size());
    const double added = static_cast<double>(after.size() - before.size());
    EXPECT_NEAR(added, p * n, 4.0 * std::sqrt(n * p * (1 - p))) << "p_leak " << p;
    for (const auto& [key, probability] : before) {
      ASSERT_EQ(after.count(key), 1U) << "an original obstacle disappeared";
      EXPECT_EQ(after.at(key), probability);
    }
    for (const auto& [key, probability] : after) {
      if (before.count(key) != 0) {
        continue;
      }
      EXPECT_NEAR(probability, 0.9, 1e-6);
      // Exactly one original lies in the 26-neighbourhood of a leaked voxel.
      int sources = 0;
      for (long dx = -1; dx <= 1; ++dx) {
        for (long dy = -1; dy <= 1; ++dy) {
          for (long dz = -1; dz <= 1; ++dz) {
            const VoxelIndex n_key{std::get<0>(key) + dx, std::get<1>(key) + dy,
                                   std::get<2>(key) + dz};
            sources += before.count(n_key) != 0 ? 1 : 0;
          }
        }
      }
      EXPECT_EQ(sources, 1);
    }
  }
}

TEST(SensingOps, LeakWithCertaintyLeaksEveryObstacleOnce) {
  ObstacleMap map = isolatedVoxels(1.0, 6, 6, 3);
  std::mt19937_64 rng(4);
  map.leakObstacles(1.0, rng);
  EXPECT_EQ(map.size(), 2U * 108U);
  ObstacleMap unchanged = isolatedVoxels(1.0, 6, 6, 3);
  unchanged.leakObstacles(0.0, rng);
  EXPECT_EQ(unchanged.size(), 108U);
}

TEST(SensingOps, LeakUsesAllNeighbourDirections) {
  ObstacleMap map = isolatedVoxels(1.0);
  const auto before = voxelsOf(map);
  std::mt19937_64 rng(5);
  map.leakObstacles(1.0, rng);
  std::size_t vertical = 0;
  std::size_t leaked = 0;
  for (const auto& entry : voxelsOf(map)) {
    const VoxelIndex& key = entry.first;
    if (before.count(key) == 0) {
      ++leaked;
      vertical += std::get<2>(key) % 3 != 0 ? 1 : 0;  // originals sit on z indices 0, 3, 6, ...
    }
  }
  // 18 of the 26 neighbours differ in z.
  EXPECT_NEAR(static_cast<double>(vertical) / static_cast<double>(leaked), 18.0 / 26.0, 0.05);
}

TEST(SensingOps, LeakRespectsLimits) {
  ObstacleMap map = isolatedVoxels(1.0);
  const AlignedBox limits(Vector3(-0.25, -0.25, 0.0), Vector3(30, 30, 30));
  std::mt19937_64 rng(6);
  map.leakObstacles(1.0, limits, rng);
  EXPECT_GT(map.size(), 2000U);
  map.forEachBox([&](const ObstacleBox& b) { EXPECT_GE(b.box.min().z(), 0.0); });
}

TEST(SensingOps, LeakRejectsInvalidProbability) {
  ObstacleMap map = isolatedVoxels(1.0, 2, 2, 2);
  std::mt19937_64 rng(7);
  EXPECT_THROW(map.leakObstacles(-0.1, rng), std::invalid_argument);
  EXPECT_THROW(map.leakObstacles(1.5, rng), std::invalid_argument);
  EXPECT_THROW(map.leakObstacles(std::nan(""), rng), std::invalid_argument);
}

TEST(SensingOps, DeleteRemovesAboutTheNonExistenceFraction) {
  ObstacleMap map = isolatedVoxels(0.8);
  const auto before = voxelsOf(map);
  std::mt19937_64 rng(8);
  map.deleteObstacles(rng);
  const double n = static_cast<double>(before.size());
  const double deleted = n - static_cast<double>(map.size());
  EXPECT_NEAR(deleted, 0.2 * n, 4.0 * std::sqrt(n * 0.2 * 0.8));
  for (const auto& entry : voxelsOf(map)) {
    EXPECT_EQ(before.count(entry.first), 1U);
  }
}

TEST(SensingOps, DeleteKeepsCertainObstacles) {
  ObstacleMap map = isolatedVoxels(1.0);
  std::mt19937_64 rng(9);
  map.deleteObstacles(rng);
  EXPECT_EQ(map.size(), 2000U);
}

ObstacleMap applySequence(std::uint64_t seed) {
  // Table 6.13 experiment 78: L(0.3)^2 I D L(0.5) on a rho = 0.1 forest.
  ForestConfig forest;
  ObstacleMap map = generateForest(forest, 1);
  std::mt19937_64 rng(seed);
  map.leakObstacles(0.3, rng);
  map.leakObstacles(0.3, rng);
  map.increaseUncertainty(rng);
  map.deleteObstacles(rng);
  map.leakObstacles(0.5, rng);
  return map;
}

TEST(SensingOps, SequencesAreDeterministicForASeed) {
  const ObstacleMap a = applySequence(42);
  const ObstacleMap b = applySequence(42);
  const ObstacleMap c = applySequence(43);
  EXPECT_EQ(a.boxes(), b.boxes());
  EXPECT_NE(a.boxes(), c.boxes());
}

}  // namespace
}  // namespace mrnav::map
