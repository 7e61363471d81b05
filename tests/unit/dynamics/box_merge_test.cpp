#include "dynamics/box_merge.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "map/generators.hpp"
#include "map/obstacle_map.hpp"

namespace mrnav::sim {
namespace {

using geometry::AlignedBox;

AlignedBox voxel(int x, int y, int z, double r) {
  return AlignedBox(Vector3(x, y, z) * r, Vector3(x + 1, y + 1, z + 1) * r);
}

double volume(const std::vector<AlignedBox>& boxes) {
  double v = 0.0;
  for (const AlignedBox& b : boxes) {
    v += b.size().prod();
  }
  return v;
}

TEST(BoxMerge, ASolidBlockBecomesOneBox) {
  std::vector<AlignedBox> voxels;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 2; ++y) {
      for (int z = 0; z < 4; ++z) {
        voxels.push_back(voxel(x, y, z, 0.5));
      }
    }
  }
  voxels.push_back(voxel(1, 1, 1, 0.5));  // duplicate
  const auto merged = mergeVoxels(voxels, 0.5);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_TRUE(merged[0].min().isApprox(Vector3::Zero()));
  EXPECT_TRUE(merged[0].max().isApprox(Vector3(1.5, 1.0, 2.0)));
}

TEST(BoxMerge, AnLShapeIsCoveredExactlyWithoutOverlap) {
  const std::vector<AlignedBox> voxels{voxel(0, 0, 0, 1), voxel(1, 0, 0, 1), voxel(2, 0, 0, 1), voxel(0, 1, 0, 1)};
  const auto merged = mergeVoxels(voxels, 1.0);
  EXPECT_EQ(merged.size(), 2u);
  EXPECT_DOUBLE_EQ(volume(merged), 4.0);
}

TEST(BoxMerge, RejectsBoxesOffTheGrid) {
  EXPECT_THROW((void)mergeVoxels({AlignedBox(Vector3(0.1, 0, 0), Vector3(0.6, 0.5, 0.5))}, 0.5),
               std::invalid_argument);
  EXPECT_THROW((void)mergeVoxels({AlignedBox(Vector3(0, 0, 0), Vector3(1, 0.5, 0.5))}, 0.5), std::invalid_argument);
}

TEST(BoxMerge, ForestMergesIntoFewBoxesCoveringTheSameVoxels) {
  map::ForestConfig forest;
  forest.forest_radius = 8.0;
  forest.density = 0.1;
  forest.tree_radius = 0.5;
  forest.resolution = 0.5;
  forest.workspace_min = Vector3(-10, -10, 0);
  forest.workspace_max = Vector3(10, 10, 5);
  const map::ObstacleMap m = map::generateForest(forest, 3);
  const auto merged = mergedObstacles(m);
  ASSERT_FALSE(m.boxes().empty());
  EXPECT_LT(merged.size() * 4, m.boxes().size());
  const double r = m.resolution();
  EXPECT_NEAR(volume(merged), double(m.boxes().size()) * r * r * r, 1e-6);
  // Every voxel centre lies in exactly one merged box.
  for (const map::ObstacleBox& b : m.boxes()) {
    int inside = 0;
    for (const AlignedBox& box : merged) {
      inside += box.contains(b.box.center()) ? 1 : 0;
    }
    EXPECT_EQ(inside, 1);
  }
}

}  // namespace
}  // namespace mrnav::sim
