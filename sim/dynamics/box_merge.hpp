#pragma once
/// Static collision geometry for the rigid-body world: the map's leaf voxels merged into fewer,
/// larger boxes (greedy box merging: grow a box from the lowest free voxel along x, then y, then
/// z while every voxel of the next slab is occupied and unclaimed). The union of the result is
/// exactly the union of the voxels and the boxes do not overlap. docs/physics.md.

#include <vector>

#include "geometry/aligned_box.hpp"

namespace mrnav::map {
class ObstacleMap;
}

namespace mrnav::sim {

/// Merges axis-aligned voxels of edge `resolution` [m] > 0 lying on one grid (corners at
/// integer multiples of resolution up to 1e-6 of it; throws std::invalid_argument otherwise).
/// Duplicate voxels are merged once. The result is sorted by minimum corner (z, y, x).
[[nodiscard]] std::vector<geometry::AlignedBox> mergeVoxels(const std::vector<geometry::AlignedBox>& voxels,
                                                          double resolution);
/// mergeVoxels() of every obstacle box of `map` (existence probabilities are ignored: every
/// obstacle is solid).
[[nodiscard]] std::vector<geometry::AlignedBox> mergedObstacles(const map::ObstacleMap& map);

}  // namespace mrnav::sim
