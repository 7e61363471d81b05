#include "map/generators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <queue>
#include <set>
#include <stdexcept>
#include <utility>

namespace mrnav::map {
namespace {

using geometry::AlignedBox;

constexpr double kPi = 3.14159265358979323846;

std::string fileBytes(const ObstacleMap& map, const std::string& name) {
  const std::string path = ::testing::TempDir() + "mrnav_gen_" + name;
  map.save(path);
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Sec. 4.6 / Table 4.3 robots: 32 on a circle of radius 20 m at z = 2.5 m.
std::vector<KeepOutRegion> circleKeepOut(double radius, double clearance) {
  std::vector<KeepOutRegion> out;
  for (int i = 0; i < 32; ++i) {
    const double angle = 2.0 * kPi * i / 32.0;
    out.push_back(
        KeepOutRegion{Vector3(radius * std::cos(angle), radius * std::sin(angle), 2.5), clearance});
  }
  return out;
}

void expectKeepOutRespected(const ObstacleMap& map, const std::vector<KeepOutRegion>& keep_out) {
  map.forEachBox([&](const ObstacleBox& b) {
    for (const KeepOutRegion& region : keep_out) {
      ASSERT_GE(b.box.distance(region.center), region.radius);
    }
  });
}

TEST(ForestGenerator, SameSeedGivesIdenticalMaps) {
  const ForestConfig config;
  const ObstacleMap a = generateForest(config, 17);
  const ObstacleMap b = generateForest(config, 17);
  EXPECT_EQ(a.boxes(), b.boxes());
  EXPECT_EQ(fileBytes(a, "forest_a.ot"), fileBytes(b, "forest_b.ot"));
}

TEST(ForestGenerator, DifferentSeedsGiveDifferentMaps) {
  const ForestConfig config;
  EXPECT_NE(generateForest(config, 1).boxes(), generateForest(config, 2).boxes());
}

TEST(ForestGenerator, DensityMatchesConfiguredRho) {
  for (const double rho : {0.0, 0.1, 0.2, 0.4, 0.6}) {
    for (const double radius : {15.0, 0.0}) {
      ForestConfig config;
      config.density = rho;
      config.forest_radius = radius;
      const ObstacleMap map = generateForest(config, 5);
      EXPECT_NEAR(forestDensity(map, config), rho, 0.002) << "rho " << rho << " radius " << radius;
    }
  }
}

TEST(ForestGenerator, Section46ForestHasComparableObstacleCount) {
  // Sec. 4.6: 10 % occupancy, radius-15 m forest, 0.5 m resolution, 2332 leaf-level boxes.
  const ForestConfig config;
  const ObstacleMap map = generateForest(config, 3);
  EXPECT_NEAR(static_cast<double>(map.size()), 2827.0, 40.0);  // 0.1 x 2827 columns x 10 layers
  EXPECT_GT(map.octreeLeafCount(), 0U);
}

TEST(ForestGenerator, TreesAreFullHeightColumnsInsideTheForest) {
  ForestConfig config;
  config.tree_height = 3.0;
  const ObstacleMap map = generateForest(config, 8);
  std::map<std::pair<long, long>, int> columns;
  map.forEachBox([&](const ObstacleBox& b) {
    const Vector3 c = b.box.center();
    EXPECT_LE(std::hypot(c.x(), c.y()), config.forest_radius);
    EXPECT_GE(b.box.min().z(), 0.0);
    EXPECT_LE(b.box.max().z(), 3.0);
    ++columns[{std::lround(std::floor(c.x() / 0.5)), std::lround(std::floor(c.y() / 0.5))}];
  });
  for (const auto& entry : columns) {
    EXPECT_EQ(entry.second, 6);
  }
}

TEST(ForestGenerator, TreesAreClippedToTheWorkspace) {
  ForestConfig config;  // 6 m trees in a 5 m workspace
  const ObstacleMap map = generateForest(config, 9);
  EXPECT_LE(map.bounds()->max().z(), 5.0);
  EXPECT_GE(map.bounds()->min().z(), 0.0);
}

TEST(ForestGenerator, KeepOutRegionsStayFree) {
  ForestConfig config;
  config.forest_radius = 0.0;
  config.density = 0.3;
  config.keep_out = circleKeepOut(20.0, 1.0);
  // Also robots inside the forest.
  const auto inner = circleKeepOut(8.0, 1.5);
  config.keep_out.insert(config.keep_out.end(), inner.begin(), inner.end());
  const ObstacleMap map = generateForest(config, 10);
  expectKeepOutRespected(map, config.keep_out);
  EXPECT_NEAR(forestDensity(map, config), 0.3, 0.002);
}

TEST(ForestGenerator, UnreachableDensityThrows) {
  ForestConfig config;
  config.forest_radius = 3.0;
  config.density = 0.5;
  config.keep_out = {KeepOutRegion{Vector3(0, 0, 2.5), 10.0}};
  EXPECT_THROW((void)generateForest(config, 1), std::runtime_error);
}

TEST(ForestGenerator, InvalidConfigReportsDottedPaths) {
  ForestConfig config;
  config.density = 1.5;
  config.resolution = -0.5;
  config.keep_out = {KeepOutRegion{Vector3::Zero(), -1.0}};
  try {
    (void)generateForest(config, 1);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("forest.density: must be in [0, 1), got 1.5"), std::string::npos) << what;
    EXPECT_NE(what.find("forest.resolution"), std::string::npos) << what;
    EXPECT_NE(what.find("forest.keep_out[0].radius"), std::string::npos) << what;
  }
}

TEST(ForestGenerator, ConfigLoadsStrictlyFromYaml) {
  const auto config = core::loadConfig<ForestConfig>(
      YAML::Load("{density: 0.2, forest_radius: 10, keep_out: [{center: [20, 0, 2], radius: 1}]}"),
      "forest");
  EXPECT_DOUBLE_EQ(config.density, 0.2);
  ASSERT_EQ(config.keep_out.size(), 1U);
  EXPECT_THROW((void)core::loadConfig<ForestConfig>(YAML::Load("{densty: 0.2}"), "forest"),
               core::ConfigError);
}

MazeConfig smallMaze() {
  MazeConfig config;
  config.cell_count = 6;
  return config;
}

/// Solid columns of the mid-height layer, as voxel indices.
std::set<std::pair<int, int>> solidColumns(const ObstacleMap& map) {
  std::set<std::pair<int, int>> solid;
  map.forEachBox([&](const ObstacleBox& b) {
    const Vector3 c = b.box.center() / map.resolution();
    solid.insert({static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))});
  });
  return solid;
}

struct Reachability {
  std::size_t enclosed{0};          // free columns not reachable from outside the maze
  std::size_t reachable_inside{0};  // free columns inside the maze bounds reachable from outside
};

/// 4-connected flood fill of free columns from a ring of columns just outside the maze bounds.
Reachability reachability(const ObstacleMap& map) {
  const auto solid = solidColumns(map);
  const AlignedBox bounds = *map.bounds();
  const double r = map.resolution();
  const int x0 = static_cast<int>(std::lround(bounds.min().x() / r)) - 1;
  const int y0 = static_cast<int>(std::lround(bounds.min().y() / r)) - 1;
  const int x1 = static_cast<int>(std::lround(bounds.max().x() / r));
  const int y1 = static_cast<int>(std::lround(bounds.max().y() / r));
  std::set<std::pair<int, int>> seen{{x0, y0}};
  std::queue<std::pair<int, int>> frontier;
  frontier.push({x0, y0});
  while (!frontier.empty()) {
    const auto [x, y] = frontier.front();
    frontier.pop();
    for (const auto& [dx, dy] :
         {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const std::pair<int, int> next{x + dx, y + dy};
      if (next.first < x0 || next.first > x1 || next.second < y0 || next.second > y1 ||
          solid.count(next) != 0 || seen.count(next) != 0) {
        continue;
      }
      seen.insert(next);
      frontier.push(next);
    }
  }
  const auto width = static_cast<std::size_t>(x1 - x0 + 1);
  const auto height = static_cast<std::size_t>(y1 - y0 + 1);
  const std::size_t ring = 2 * (width + height) - 4;
  Reachability out;
  out.enclosed = width * height - solid.size() - seen.size();
  out.reachable_inside = seen.size() - ring;
  return out;
}

TEST(MazeGenerator, SameSeedGivesIdenticalMaps) {
  const MazeConfig config;
  const ObstacleMap a = generateMaze(config, 4);
  const ObstacleMap b = generateMaze(config, 4);
  EXPECT_EQ(a.boxes(), b.boxes());
  EXPECT_EQ(fileBytes(a, "maze_a.bt"), fileBytes(b, "maze_b.bt"));
}

TEST(MazeGenerator, TenSeedsGiveTenDifferentMazes) {
  // Table 4.2 averages over ten maze seeds.
  const MazeConfig config;
  std::set<std::vector<std::pair<int, int>>> distinct;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto solid = solidColumns(generateMaze(config, seed));
    distinct.insert(std::vector<std::pair<int, int>>(solid.begin(), solid.end()));
  }
  EXPECT_EQ(distinct.size(), 10U);
}

TEST(MazeGenerator, EveryCorridorIsReachableThroughTheEntrances) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Reachability result = reachability(generateMaze(MazeConfig{}, seed));
    EXPECT_EQ(result.enclosed, 0U) << "seed " << seed;
    EXPECT_GT(result.reachable_inside, 100U * 25U) << "seed " << seed;
  }
}

TEST(MazeGenerator, WithoutEntrancesTheMazeIsClosed) {
  MazeConfig config = smallMaze();
  config.entrances_per_side = 0;
  const ObstacleMap map = generateMaze(config, 1);
  // 6 x 6 cells of 5 x 5 free voxels each plus the 35 spanning-tree doors of 2 voxels, all
  // enclosed.
  const Reachability result = reachability(map);
  EXPECT_EQ(result.reachable_inside, 0U);
  EXPECT_GE(result.enclosed, 36U * 25U + 35U * 2U);
}

TEST(MazeGenerator, OuterWallHasTheConfiguredEntrances) {
  MazeConfig config = smallMaze();
  config.entrances_per_side = 3;
  const ObstacleMap map = generateMaze(config, 2);
  const auto solid = solidColumns(map);
  const double r = map.resolution();
  const int x_west = static_cast<int>(std::lround(map.bounds()->min().x() / r));
  const int y_south = static_cast<int>(std::lround(map.bounds()->min().y() / r));
  int gaps = 0;
  bool in_gap = false;
  for (int v = 0; v < 6 * 6 + 1; ++v) {
    const bool free = solid.count({x_west, y_south + v}) == 0;
    gaps += free && !in_gap ? 1 : 0;
    in_gap = free;
  }
  EXPECT_EQ(gaps, 3);
}

TEST(MazeGenerator, DoorsAreChokeRegions) {
  // Inner doors are door_width (1 m = 2 voxels) wide, narrower than the 2.5 m corridors.
  MazeConfig config = smallMaze();
  config.extra_opening_probability = 1.0;  // every inner wall has a door
  const ObstacleMap map = generateMaze(config, 3);
  const auto solid = solidColumns(map);
  const double r = map.resolution();
  const int x0 = static_cast<int>(std::lround(map.bounds()->min().x() / r));
  const int y0 = static_cast<int>(std::lround(map.bounds()->min().y() / r));
  // Inner x-line 1 (voxel column x0 + 6): every cell row has one gap of exactly 2 voxels.
  for (int row = 0; row < 6; ++row) {
    int free = 0;
    for (int v = row * 6 + 1; v < (row + 1) * 6; ++v) {
      free += solid.count({x0 + 6, y0 + v}) == 0 ? 1 : 0;
    }
    EXPECT_EQ(free, 2) << "row " << row;
  }
}

TEST(MazeGenerator, WallsSpanTheConfiguredHeight) {
  MazeConfig config = smallMaze();
  config.wall_height = 2.0;
  const ObstacleMap map = generateMaze(config, 5);
  EXPECT_DOUBLE_EQ(map.bounds()->min().z(), 0.0);
  EXPECT_DOUBLE_EQ(map.bounds()->max().z(), 2.0);
  EXPECT_EQ(map.size() % 4, 0U);
}

TEST(MazeGenerator, LowWallsKeepTheCorridorsAndDoorsOfTheSeed) {
  // A 3D maze is the same seed's 2D maze with some wall segments lowered.
  MazeConfig flat = smallMaze();
  MazeConfig low = flat;
  low.low_wall_probability = 0.5;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    EXPECT_EQ(solidColumns(generateMaze(flat, seed)), solidColumns(generateMaze(low, seed)))
        << "seed " << seed;
  }
}

TEST(MazeGenerator, LowWallsHaveTheConfiguredHeightAndPostsStayFull) {
  // Top of every solid column (the map stores voxels).
  const auto columnTops = [](const ObstacleMap& map) {
    std::map<std::pair<int, int>, double> top;
    map.forEachBox([&](const ObstacleBox& b) {
      const Vector3 c = b.box.center() / map.resolution();
      double& t = top[{static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))}];
      t = std::max(t, b.box.max().z());
    });
    std::map<double, std::size_t> count;
    for (const auto& [column, t] : top) {
      ++count[t];
    }
    return count;
  };
  MazeConfig config = smallMaze();
  config.low_wall_probability = 1.0;
  config.low_wall_height = 3.5;
  const std::map<double, std::size_t> tops = columnTops(generateMaze(config, 2));
  ASSERT_EQ(tops.size(), 2U);
  ASSERT_EQ(tops.count(3.5), 1U);
  ASSERT_EQ(tops.count(5.0), 1U);
  // Every segment is low, only the 7 x 7 corner posts (1 x 1 voxel each) are full height.
  EXPECT_EQ(tops.at(5.0), 49U);
  config.low_wall_probability = 0.0;
  const std::map<double, std::size_t> flat = columnTops(generateMaze(config, 2));
  ASSERT_EQ(flat.size(), 1U);
  EXPECT_EQ(flat.begin()->first, 5.0);
}

TEST(MazeGenerator, KeepOutRegionsStayFree) {
  MazeConfig config;
  config.keep_out = circleKeepOut(20.0, 1.0);
  config.keep_out.push_back(KeepOutRegion{Vector3(0, 0, 1), 2.0});
  const ObstacleMap map = generateMaze(config, 6);
  expectKeepOutRespected(map, config.keep_out);
}

TEST(MazeGenerator, InvalidConfigIsRejected) {
  MazeConfig config;
  config.door_width = 3.0;  // wider than the 2.5 m corridor
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config = MazeConfig{};
  config.cell_size = 3.2;  // not a multiple of 0.5
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config = MazeConfig{};
  config.cell_count = 20;  // 60 m does not fit the 50 m workspace
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config = MazeConfig{};
  config.entrances_per_side = 11;
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config = MazeConfig{};
  config.low_wall_probability = 1.5;
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config = MazeConfig{};
  config.low_wall_probability = 0.5;
  config.low_wall_height = 5.0;  // not below wall_height
  EXPECT_THROW((void)generateMaze(config, 1), core::ConfigError);
  config.low_wall_probability = 0.0;  // the height does not matter without low walls
  EXPECT_NO_THROW((void)generateMaze(config, 1));
}

}  // namespace
}  // namespace mrnav::map
