#include "map/obstacle_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "map/convex_distance.hpp"
#include "map/generators.hpp"
#include "test_maps.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;
using geometry::ConvexPolytope;
using testing_support::randomBoxMap;
using testing_support::uniform;

AlignedBox box(const Vector3& lo, const Vector3& hi) { return AlignedBox(lo, hi); }

std::vector<ObstacleBox> bruteIntersecting(const ObstacleMap& map, const AlignedBox& query) {
  std::vector<ObstacleBox> out;
  map.forEachBox([&](const ObstacleBox& b) {
    if (b.box.intersects(query)) {
      out.push_back(b);
    }
  });
  return out;
}

/// Random query boxes: unaligned, voxel-aligned (touching cases) and degenerate.
AlignedBox randomQuery(std::mt19937_64& rng, double extent, double max_size) {
  const int kind = static_cast<int>(uniform(rng, 0, 3));
  Vector3 center(uniform(rng, -extent, extent), uniform(rng, -extent, extent), uniform(rng, -1, 6));
  Vector3 size(uniform(rng, 0, max_size), uniform(rng, 0, max_size), uniform(rng, 0, max_size));
  if (kind == 1) {
    center = (center / 0.5).array().round() * 0.5;
    size = (size / 0.5).array().round() * 0.5;
  } else if (kind == 2) {
    size.setZero();
  }
  return AlignedBox::fromCenterSize(center, size);
}

ForestConfig benchmarkForest() {
  ForestConfig config;
  config.forest_radius = 0.0;
  config.density = 0.1;
  return config;
}

TEST(ObstacleMap, RejectsNonPositiveOrNonFiniteResolution) {
  for (const double resolution :
       {-0.5, 0.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(ObstacleMap map(resolution), std::invalid_argument) << resolution;
  }
}

TEST(ObstacleMap, EmptyMapHasNoBoxesAndNoBounds) {
  const ObstacleMap map(0.5);
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.size(), 0U);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.5);
  EXPECT_FALSE(map.bounds().has_value());
  std::vector<ObstacleBox> out;
  map.boxesIntersecting(box(Vector3::Constant(-100), Vector3::Constant(100)), out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(map.anyIntersecting(box(Vector3::Constant(-100), Vector3::Constant(100))));
}

TEST(ObstacleMap, AddBoxMarksTheLeafVoxelsItCovers) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Ones()), 0.9);
  ASSERT_EQ(map.size(), 8U);
  for (const ObstacleBox& b : map.boxes()) {
    EXPECT_NEAR(b.box.size().x(), 0.5, 1e-12);
    EXPECT_TRUE(box(Vector3::Zero(), Vector3::Ones()).contains(b.box));
    EXPECT_NEAR(b.existence_probability, 0.9, 1e-6);
  }
  EXPECT_EQ(*map.bounds(), box(Vector3::Zero(), Vector3::Ones()));
}

TEST(ObstacleMap, UnalignedBoxMarksEveryOverlappedVoxel) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3(0.1, 0.1, 0.1), Vector3(0.6, 0.4, 1.2)));
  // x: [0, 0.5], [0.5, 1]; y: [0, 0.5]; z: [0, 0.5], [0.5, 1], [1, 1.5].
  EXPECT_EQ(map.size(), 6U);
  EXPECT_EQ(*map.bounds(), box(Vector3::Zero(), Vector3(1.0, 0.5, 1.5)));
}

TEST(ObstacleMap, BoxTouchingAVoxelFaceDoesNotMarkIt) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3(0.5 + 1e-12, 0.5, 0.5)));
  EXPECT_EQ(map.size(), 1U);
}

TEST(ObstacleMap, DegenerateBoxMarksTheVoxelContainingIt) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3(0.7, -0.2, 1.0), Vector3(0.7, -0.2, 1.0)));
  ASSERT_EQ(map.size(), 1U);
  EXPECT_EQ(map.boxes()[0].box, box(Vector3(0.5, -0.5, 1.0), Vector3(1.0, 0.0, 1.5)));
}

TEST(ObstacleMap, AddBoxOverwritesProbabilities) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Ones()), 0.95);
  map.addBox(box(Vector3::Zero(), Vector3::Constant(0.5)), 0.6);
  ASSERT_EQ(map.size(), 8U);
  int low = 0;
  for (const ObstacleBox& b : map.boxes()) {
    low += b.existence_probability < 0.7 ? 1 : 0;
  }
  EXPECT_EQ(low, 1);
}

TEST(ObstacleMap, ProbabilityOneIsKeptExactly) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Ones()), 1.0);
  for (const ObstacleBox& b : map.boxes()) {
    EXPECT_EQ(b.existence_probability, 1.0);
  }
}

TEST(ObstacleMap, RejectsProbabilitiesOutsideHalfOpenUnitInterval) {
  ObstacleMap map(0.5);
  const AlignedBox unit(Vector3::Zero(), Vector3::Ones());
  EXPECT_THROW(map.addBox(unit, 0.5), std::invalid_argument);
  EXPECT_THROW(map.addBox(unit, 0.2), std::invalid_argument);
  EXPECT_THROW(map.addBox(unit, 1.01), std::invalid_argument);
  EXPECT_THROW(map.addBox(unit, std::nan("")), std::invalid_argument);
  EXPECT_TRUE(map.empty());
}

TEST(ObstacleMap, RejectsBoxesOutsideTheOctreeRange) {
  ObstacleMap map(0.5);
  EXPECT_THROW(map.addBox(box(Vector3(20000, 0, 0), Vector3(20001, 1, 1))), std::invalid_argument);
  EXPECT_TRUE(map.empty());
}

TEST(ObstacleMap, RejectsBoxesWithTooManyVoxels) {
  ObstacleMap map(0.01);
  EXPECT_THROW(map.addBox(box(Vector3::Zero(), Vector3::Constant(100))), std::invalid_argument);
}

TEST(ObstacleMap, RemoveBoxDeletesCoveredObstacles) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3(2, 2, 2)));
  map.removeBox(box(Vector3::Zero(), Vector3(1, 2, 2)));
  EXPECT_EQ(map.size(), 32U);
  EXPECT_EQ(*map.bounds(), box(Vector3(1, 0, 0), Vector3(2, 2, 2)));
}

TEST(ObstacleMap, CopiesAreIndependent) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Ones()));
  ObstacleMap copy = map;
  copy.addBox(box(Vector3(5, 5, 0), Vector3(6, 6, 1)));
  EXPECT_EQ(map.size(), 8U);
  EXPECT_EQ(copy.size(), 16U);
  ObstacleMap moved = std::move(copy);
  EXPECT_EQ(moved.size(), 16U);
  map = moved;
  EXPECT_EQ(map.size(), 16U);
}

TEST(ObstacleMap, PrunedNodesAreReportedAsLeafVoxels) {
  ObstacleMap map(0.5);
  // An aligned 4 m cube prunes to one octree node but is 512 leaf-level obstacles.
  map.addBox(box(Vector3::Zero(), Vector3::Constant(4.0)));
  EXPECT_EQ(map.size(), 512U);
  EXPECT_LT(map.octreeLeafCount(), 512U);
}

TEST(ObstacleMap, TouchingQueryIntersects) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Constant(0.5)));
  EXPECT_TRUE(map.anyIntersecting(box(Vector3(0.5, 0, 0), Vector3(1, 0.5, 0.5))));
  EXPECT_TRUE(map.anyIntersecting(box(Vector3::Constant(0.5), Vector3::Constant(0.5))));
  EXPECT_FALSE(map.anyIntersecting(box(Vector3(0.5 + 1e-9, 0, 0), Vector3(1, 0.5, 0.5))));
}

TEST(ObstacleMap, BoxQueriesMatchBruteForceOnRandomBoxMaps) {
  const ObstacleMap map = randomBoxMap(11, 400);
  ASSERT_GT(map.size(), 1000U);
  std::mt19937_64 rng(5);
  std::vector<ObstacleBox> out;
  std::size_t nonempty = 0;
  for (int i = 0; i < 5000; ++i) {
    const AlignedBox query = randomQuery(rng, 12.0, 3.0);
    out.clear();
    map.boxesIntersecting(query, out);
    const auto expected = bruteIntersecting(map, query);
    ASSERT_EQ(out, expected) << "query " << i;
    ASSERT_EQ(map.anyIntersecting(query), !expected.empty()) << "query " << i;
    nonempty += expected.empty() ? 0 : 1;
  }
  EXPECT_GT(nonempty, 500U);
}

TEST(ObstacleMap, BoxQueriesMatchBruteForceOnForest) {
  const ObstacleMap map = generateForest(benchmarkForest(), 3);
  std::mt19937_64 rng(6);
  std::vector<ObstacleBox> out;
  for (int i = 0; i < 3000; ++i) {
    const AlignedBox query = randomQuery(rng, 26.0, 2.0);
    out.clear();
    map.boxesIntersecting(query, out);
    ASSERT_EQ(out, bruteIntersecting(map, query)) << "query " << i;
  }
}

TEST(ObstacleMap, BoxQueriesMatchBruteForceOnVeryWideMaps) {
  // 2800 x 2800 voxel columns exceed the dense column table, which then coarsens.
  std::mt19937_64 rng(8);
  ObstacleMap map(0.5);
  std::vector<ObstacleBox> boxes;
  for (int i = 0; i < 3000; ++i) {
    const Vector3 center(uniform(rng, -700, 700), uniform(rng, -700, 700), uniform(rng, 0, 5));
    boxes.push_back(ObstacleBox{AlignedBox::fromCenterSize(center, Vector3::Constant(1.2)), 1.0});
  }
  boxes.push_back(ObstacleBox{box(Vector3(-700, -700, 0), Vector3(-699, -699, 1)), 1.0});
  boxes.push_back(ObstacleBox{box(Vector3(699, 699, 0), Vector3(700, 700, 1)), 1.0});
  map.addBoxes(boxes);
  std::vector<ObstacleBox> out;
  for (int i = 0; i < 3000; ++i) {
    const Vector3 center(uniform(rng, -700, 700), uniform(rng, -700, 700), uniform(rng, -1, 6));
    const AlignedBox query =
        i % 2 == 0 ? AlignedBox::fromCenterSize(center, Vector3::Constant(30))
                   : AlignedBox::fromCenterSize(boxes[static_cast<std::size_t>(i)].box.center(),
                                                Vector3::Constant(uniform(rng, 0, 2)));
    out.clear();
    map.boxesIntersecting(query, out);
    ASSERT_EQ(out, bruteIntersecting(map, query)) << "query " << i;
  }
}

TEST(ObstacleMap, BoxQueriesAppendToOutput) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3::Ones()));
  std::vector<ObstacleBox> out(3);
  map.boxesIntersecting(box(Vector3::Zero(), Vector3::Ones()), out);
  EXPECT_EQ(out.size(), 11U);
}

ConvexPolytope randomShape(std::mt19937_64& rng, double extent) {
  const Vector3 center(uniform(rng, -extent, extent), uniform(rng, -extent, extent),
                       uniform(rng, -1, 6));
  const int count = 1 + static_cast<int>(uniform(rng, 0, 16));
  const double spread = uniform(rng, 0, 2);
  Points vertices;
  for (int i = 0; i < count; ++i) {
    vertices.push_back(
        center + spread * Vector3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
  }
  return ConvexPolytope(vertices);
}

TEST(ObstacleMap, NearQueriesMatchBruteForce) {
  const ObstacleMap map = randomBoxMap(12, 300);
  std::mt19937_64 rng(7);
  std::vector<ObstacleBox> out;
  std::size_t found = 0;
  for (int i = 0; i < 1500; ++i) {
    const ConvexPolytope shape = randomShape(rng, 11.0);
    const double distance = uniform(rng, 0, 2);
    out.clear();
    map.boxesNear(shape, distance, out);
    std::size_t next = 0;
    for (const ObstacleBox& b : map.boxes()) {
      const double d = boxPolytopeDistance(b.box, shape);
      const bool reported = next < out.size() && out[next] == b;
      if (reported) {
        ++next;
        EXPECT_LE(d, distance + 1e-8) << "query " << i;
      } else {
        EXPECT_GT(d, distance - 1e-8) << "query " << i << " missed a box at distance " << d;
      }
    }
    EXPECT_EQ(next, out.size()) << "results out of boxes() order, query " << i;
    found += out.size();
  }
  EXPECT_GT(found, 1000U);
}

TEST(ObstacleMap, NearQueryWithZeroDistanceReturnsIntersectingBoxes) {
  ObstacleMap map(0.5);
  map.addBox(box(Vector3::Zero(), Vector3(2, 0.5, 0.5)));
  std::vector<ObstacleBox> out;
  map.boxesNear(ConvexPolytope(Points{Vector3(0.75, 0.25, 0.25)}), 0.0, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].box, box(Vector3(0.5, 0, 0), Vector3(1, 0.5, 0.5)));
  out.clear();
  map.boxesNear(ConvexPolytope(Points{Vector3(0.75, 1.5, 0.25)}), 1.0, out);
  ASSERT_EQ(out.size(), 1U);  // exactly 1 m away counts
  EXPECT_EQ(out[0].box, box(Vector3(0.5, 0, 0), Vector3(1, 0.5, 0.5)));
}

TEST(ObstacleMap, NearQueryRejectsBadArguments) {
  const ObstacleMap map(0.5);
  std::vector<ObstacleBox> out;
  const ConvexPolytope point(Points{Vector3::Zero()});
  EXPECT_THROW(map.boxesNear(point, -1.0, out), std::invalid_argument);
  EXPECT_THROW(map.boxesNear(point, std::nan(""), out), std::invalid_argument);
  EXPECT_THROW(map.boxesNear(ConvexPolytope(), 1.0, out), std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::map
