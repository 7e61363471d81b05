#include "dynamics/box_merge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "map/obstacle_map.hpp"

namespace mrnav::sim {
namespace {

using Key = std::array<std::int64_t, 3>;

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int64_t v : k) {
      h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

std::int64_t gridIndex(double coordinate, double resolution) {
  const double scaled = coordinate / resolution;
  const double rounded = std::round(scaled);
  if (std::abs(scaled - rounded) > 1e-6 || !std::isfinite(scaled)) {
    throw std::invalid_argument("mergeVoxels: corner " + std::to_string(coordinate) + " is not on the grid of " +
                                std::to_string(resolution) + " m");
  }
  return static_cast<std::int64_t>(rounded);
}

}  // namespace

std::vector<geometry::AlignedBox> mergeVoxels(const std::vector<geometry::AlignedBox>& voxels, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("mergeVoxels: resolution must be finite and > 0");
  }
  // Occupied voxel -> claimed by a merged box yet.
  std::unordered_map<Key, bool, KeyHash> occupied;
  std::vector<Key> keys;
  for (const geometry::AlignedBox& v : voxels) {
    Key lo{};
    for (int a = 0; a < 3; ++a) {
      lo[static_cast<std::size_t>(a)] = gridIndex(v.min()[a], resolution);
      if (gridIndex(v.max()[a], resolution) != lo[static_cast<std::size_t>(a)] + 1) {
        throw std::invalid_argument("mergeVoxels: a box is not one voxel of edge " + std::to_string(resolution));
      }
    }
    if (occupied.emplace(lo, false).second) {
      keys.push_back(lo);
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  auto freeAt = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto it = occupied.find(Key{x, y, z});
    return it != occupied.end() && !it->second;
  };
  std::vector<geometry::AlignedBox> merged;
  for (const Key& start : keys) {
    if (occupied[start]) {
      continue;
    }
    const std::int64_t x0 = start[0];
    const std::int64_t y0 = start[1];
    const std::int64_t z0 = start[2];
    std::int64_t x1 = x0 + 1;
    while (freeAt(x1, y0, z0)) {
      ++x1;
    }
    auto rowFree = [&](std::int64_t y, std::int64_t z) {
      for (std::int64_t x = x0; x < x1; ++x) {
        if (!freeAt(x, y, z)) {
          return false;
        }
      }
      return true;
    };
    std::int64_t y1 = y0 + 1;
    while (rowFree(y1, z0)) {
      ++y1;
    }
    auto slabFree = [&](std::int64_t z) {
      for (std::int64_t y = y0; y < y1; ++y) {
        if (!rowFree(y, z)) {
          return false;
        }
      }
      return true;
    };
    std::int64_t z1 = z0 + 1;
    while (slabFree(z1)) {
      ++z1;
    }
    for (std::int64_t z = z0; z < z1; ++z) {
      for (std::int64_t y = y0; y < y1; ++y) {
        for (std::int64_t x = x0; x < x1; ++x) {
          occupied[Key{x, y, z}] = true;
        }
      }
    }
    merged.emplace_back(Vector3(double(x0), double(y0), double(z0)) * resolution,
                        Vector3(double(x1), double(y1), double(z1)) * resolution);
  }
  return merged;
}

std::vector<geometry::AlignedBox> mergedObstacles(const map::ObstacleMap& map) {
  std::vector<geometry::AlignedBox> voxels;
  voxels.reserve(map.boxes().size());
  for (const map::ObstacleBox& b : map.boxes()) {
    voxels.push_back(b.box);
  }
  return mergeVoxels(voxels, map.resolution());
}

}  // namespace mrnav::sim
