#pragma once
// Shared fixtures for the map tests: seeded random obstacle maps.

#include <random>

#include "map/obstacle_map.hpp"

namespace mrnav::map::testing_support {

/// Uniform double in [lo, hi).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// `count` random boxes (0.1 - 2 m edges, unaligned) with probabilities in (0.5, 1] inside
/// [-10, 10]^2 x [0, 5] at 0.5 m resolution.
inline ObstacleMap randomBoxMap(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  ObstacleMap map(0.5);
  std::vector<ObstacleBox> boxes;
  for (int i = 0; i < count; ++i) {
    const Vector3 center(uniform(rng, -10, 10), uniform(rng, -10, 10), uniform(rng, 0, 5));
    const Vector3 size(uniform(rng, 0.1, 2), uniform(rng, 0.1, 2), uniform(rng, 0.1, 2));
    boxes.push_back(
        ObstacleBox{geometry::AlignedBox::fromCenterSize(center, size), uniform(rng, 0.51, 1.0)});
  }
  map.addBoxes(boxes);
  return map;
}

}  // namespace mrnav::map::testing_support
