#include "search/grid_path.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>

#include "map/obstacle_map.hpp"

namespace mrnav::search {
namespace {

using geometry::AlignedBox;

double pathLength(const Points& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += (path[i] - path[i - 1]).norm();
  }
  return length;
}

GridPathQuery query(const Vector3& start, const Vector3& goal, double step) {
  GridPathQuery q;
  q.start = start;
  q.goal = goal;
  q.step = step;
  q.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  q.workspace = AlignedBox(Vector3(-10, -10, 0), Vector3(10, 10, 3));
  return q;
}

/// A wall across x = 0 from y = -4 to 4, full height.
map::ObstacleMap wallMap() {
  map::ObstacleMap m(0.5);
  m.addBox(AlignedBox(Vector3(-0.25, -4.0, 0.0), Vector3(0.25, 4.0, 3.0)));
  return m;
}

void expectValid(const map::ObstacleMap& m, const GridPathQuery& q, const Points& path) {
  ASSERT_GE(path.size(), 2U);
  EXPECT_EQ(path.front(), q.start);
  EXPECT_EQ(path.back(), q.goal);
  const AlignedBox free_region(q.workspace.min() - q.shape.min(),
                               q.workspace.max() - q.shape.max());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_TRUE(free_region.contains(path[i])) << "waypoint " << i;
    if (i > 0) {
      EXPECT_TRUE(sweepFree(m, q.shape, path[i - 1], path[i])) << "segment " << i;
    }
  }
}

TEST(GridPath, StraightOnEmptyMap) {
  const map::ObstacleMap empty(0.5);
  const GridPathQuery q = query(Vector3(0, 0, 1), Vector3(3, 0, 1), 1.0);
  const auto path = shortestGridPath(empty, q);
  ASSERT_TRUE(path);
  expectValid(empty, q, *path);
  EXPECT_NEAR(pathLength(*path), 3.0, 1e-12);
}

TEST(GridPath, GoesAroundAWall) {
  const map::ObstacleMap m = wallMap();
  const GridPathQuery q = query(Vector3(-3, 0, 1.5), Vector3(3, 0, 1.5), 0.5);
  ASSERT_FALSE(sweepFree(m, q.shape, q.start, q.goal));
  const auto path = shortestGridPath(m, q);
  ASSERT_TRUE(path);
  expectValid(m, q, *path);
  // The detour must pass a wall end at |y| >= 4 + shape half size.
  double max_abs_y = 0.0;
  for (const Vector3& p : *path) {
    max_abs_y = std::max(max_abs_y, std::abs(p.y()));
  }
  EXPECT_GE(max_abs_y, 4.1);
  EXPECT_GT(pathLength(*path), 2.0 * std::hypot(3.0, 4.1) - 1e-9);
}

TEST(GridPath, NegativeCoordinatesStayOnTheStartAlignedGrid) {
  const map::ObstacleMap m = wallMap();
  const GridPathQuery q = query(Vector3(-3.3, -2.7, 0.9), Vector3(2.9, 1.3, 1.4), 0.5);
  const auto path = shortestGridPath(m, q);
  ASSERT_TRUE(path);
  expectValid(m, q, *path);
  for (std::size_t i = 0; i + 1 < path->size(); ++i) {
    const Vector3 cells = ((*path)[i] - q.start) / q.step;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(cells[a], std::round(cells[a]), 1e-9);
    }
  }
}

TEST(GridPath, IsDeterministic) {
  const map::ObstacleMap m = wallMap();
  const GridPathQuery q = query(Vector3(-3, 1, 1.5), Vector3(3, -1, 1.0), 0.5);
  const auto a = shortestGridPath(m, q);
  const auto b = shortestGridPath(m, q);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
}

TEST(GridPath, RejectsGoalInsideObstacle) {
  const map::ObstacleMap m = wallMap();
  EXPECT_FALSE(shortestGridPath(m, query(Vector3(-3, 0, 1), Vector3(0, 0, 1), 0.5)));
}

TEST(GridPath, RejectsEndpointsOutsideTheWorkspace) {
  const map::ObstacleMap empty(0.5);
  EXPECT_FALSE(shortestGridPath(empty, query(Vector3(-3, 0, 1), Vector3(9.95, 0, 1), 0.5)));
  EXPECT_FALSE(shortestGridPath(empty, query(Vector3(-3, 0, 0.05), Vector3(3, 0, 1), 0.5)));
}

TEST(GridPath, ReportsNoPathToAnEnclosedGoal) {
  map::ObstacleMap m(0.5);
  // A closed shell around the goal (3, 0, 1.5).
  m.addBox(AlignedBox(Vector3(2.0, -1.0, 0.0), Vector3(4.0, 1.0, 3.0)));
  m.removeBox(AlignedBox(Vector3(2.5, -0.5, 0.5), Vector3(3.5, 0.5, 2.5)));
  GridPathQuery q = query(Vector3(-3, 0, 1.5), Vector3(3, 0, 1.5), 1.0);
  q.workspace = AlignedBox(Vector3(-5, -3, 0), Vector3(6, 3, 3));
  EXPECT_FALSE(shortestGridPath(m, q));
}

TEST(GridPath, HonoursTheStopCondition) {
  const map::ObstacleMap m = wallMap();
  const GridPathQuery q = query(Vector3(-8, 0, 1.5), Vector3(8, 0, 1.5), 0.25);
  ASSERT_TRUE(shortestGridPath(m, q));
  auto flag = std::make_shared<std::atomic<bool>>(true);
  EXPECT_FALSE(shortestGridPath(m, q, core::StopCondition::cancelFlag(flag)));
}

TEST(SweepFree, TouchingCountsAsCollisionAndGapsDoNot) {
  map::ObstacleMap m(0.5);
  m.addBox(AlignedBox(Vector3(0.0, 0.0, 0.0), Vector3(0.5, 0.5, 0.5)));
  const AlignedBox shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  EXPECT_FALSE(sweepFree(m, shape, Vector3(-1.0, 0.25, 0.25), Vector3(1.0, 0.25, 0.25)));
  EXPECT_FALSE(sweepFree(m, shape, Vector3(-0.1, 0.25, 0.25), Vector3(-0.1, 0.25, 0.25)));
  EXPECT_TRUE(sweepFree(m, shape, Vector3(-0.11, -1.0, 0.25), Vector3(-0.11, 1.0, 0.25)));
  // A diagonal sweep that clips only the corner region of the swept hull.
  EXPECT_TRUE(sweepFree(m, shape, Vector3(-0.5, 0.6, 0.25), Vector3(0.6, 1.7, 0.25)));
  EXPECT_FALSE(sweepFree(m, shape, Vector3(-0.5, 0.0, 0.25), Vector3(0.6, 1.1, 0.25)));
}

}  // namespace
}  // namespace mrnav::search
