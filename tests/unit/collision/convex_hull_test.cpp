#include "collision/detail/gjk.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace mrnav::collision::detail {
namespace {

using test::SceneGenerator;

// Every input point lies behind every facet, and every edge is shared by exactly two facets.
void expectClosedConvexHull(const ConvexHull& hull, const Points& input) {
  ASSERT_EQ(hull.dimension, 3);
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : hull.faces) {
    const Vector3& a = hull.points[static_cast<std::size_t>(f[0])];
    const Vector3 n = (hull.points[static_cast<std::size_t>(f[1])] - a)
                          .cross(hull.points[static_cast<std::size_t>(f[2])] - a);
    ASSERT_GT(n.norm(), 0.0);
    for (const Vector3& p : input) {
      EXPECT_LE(n.normalized().dot(p - a), 1e-9);
    }
    for (int k = 0; k < 3; ++k) {
      ++edges[{f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]}];
    }
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1U);
  }
}

TEST(ConvexHull, CubeHasTwelveTrianglesAndDropsInteriorPoints) {
  Points cube;
  for (int k = 0; k < 8; ++k) {
    cube.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  }
  cube.emplace_back(0.5, 0.5, 0.5);
  cube.emplace_back(0.5, 0.5, 1.0);  // on a face
  cube.push_back(cube.front());      // duplicate
  const ConvexHull hull = convexHull(span(cube));
  expectClosedConvexHull(hull, cube);
  EXPECT_EQ(hull.points.size(), 10U);
  EXPECT_EQ(hull.faces.size(), 12U);
}

TEST(ConvexHull, RandomCloudsAndSweptBoxesAreClosedAndConvex) {
  SceneGenerator gen(41);
  for (int k = 0; k < 200; ++k) {
    Points cloud = gen.cloud(gen.uniformVector(-1, 1), 1.0, gen.uniformInt(4, 60));
    const ConvexHull hull = convexHull(span(cloud));
    if (hull.dimension == 3) {
      expectClosedConvexHull(hull, cloud);
    }
    const test::SweptBox swept = gen.sweptBox(gen.uniformVector(-1, 1), 0.1, 0.5, 0.3, 1.5);
    const geometry::ConvexPolytope region = swept.polytope();
    const Points& vertices = region.vertices();
    expectClosedConvexHull(convexHull(span(vertices)), vertices);
  }
}

TEST(ConvexHull, ReportsLowerDimensions) {
  EXPECT_EQ(convexHull(PointSpan{}).dimension, -1);
  const Points point{Vector3(1, 1, 1), Vector3(1, 1, 1)};
  EXPECT_EQ(convexHull(span(point)).dimension, 0);
  const Points line{Vector3(0, 0, 0), Vector3(1, 1, 1), Vector3(2, 2, 2)};
  const ConvexHull l = convexHull(span(line));
  EXPECT_EQ(l.dimension, 1);
  EXPECT_NEAR(std::abs(l.direction.dot(Vector3(1, 1, 1).normalized())), 1.0, 1e-15);
  const Points square{Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(0, 1, 0),
                      Vector3(0.5, 0.5, 0)};
  const ConvexHull s = convexHull(span(square));
  EXPECT_EQ(s.dimension, 2);
  EXPECT_EQ(s.polygon.size(), 4U);
  EXPECT_NEAR(std::abs(s.normal.z()), 1.0, 1e-15);
}

TEST(Gjk, SetComparisonIsOrderIndependent) {
  Points a{Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0)};
  Points b{Vector3(0, 1, 0), Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(1, 0, 0)};
  EXPECT_EQ(compareSets(span(a), span(b)), 0);
  b.emplace_back(0.5, 0.5, 0.0);
  EXPECT_NE(compareSets(span(a), span(b)), 0);
  EXPECT_EQ(compareSets(span(a), span(b)), -compareSets(span(b), span(a)));
}

TEST(Gjk, ConvergesWithThePassedKktTestOnRandomPairs) {
  SceneGenerator gen(42);
  int separated = 0;
  for (int k = 0; k < 8000; ++k) {
    Points a;
    Points b;
    switch (k % 4) {
      case 0:
        a = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 20));
        b = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 20));
        break;
      case 1: {
        const geometry::AlignedBox robot = gen.box(gen.uniformVector(-5, 5), 0.1, 0.5);
        const auto corners = robot.vertices();
        a.assign(corners.begin(), corners.end());
        b = gen.sweptBox(robot.center() + gen.uniform(0.0, 1.5) * gen.unitVector(), 0.1, 0.5, 0.3,
                         1.5)
                .polytope()
                .vertices();
        break;
      }
      case 2: {
        // Grid-aligned cells and sweeps: many ties, exact contacts.
        const Vector3 u = gen.uniformVector(-3, 3);
        const Vector3 p = u.array().round().matrix();
        const auto grid = [&gen]() -> Vector3 {
          return 0.5 * Vector3(gen.uniformInt(-2, 2), gen.uniformInt(-2, 2), gen.uniformInt(-2, 2));
        };
        const geometry::AlignedBox cell(p, p + Vector3::Constant(0.5));
        const auto corners = cell.vertices();
        a.assign(corners.begin(), corners.end());
        const Vector3 q = p + grid();
        b = geometry::sweep(geometry::AlignedBox(Vector3::Zero(), Vector3::Constant(0.5)), q,
                            q + grid())
                .vertices();
        break;
      }
      default: {
        // Gaps from 1e-12 m to 0.1 m.
        const double ra = gen.uniform(0.1, 1.0);
        const double rb = gen.uniform(0.1, 1.0);
        const Vector3 ca = gen.uniformVector(-3, 3);
        const Vector3 cb = ca + (ra + rb + std::pow(10.0, gen.uniform(-12, -1))) * gen.unitVector();
        a = gen.cloud(ca, ra, gen.uniformInt(1, 20));
        b = gen.cloud(cb, rb, gen.uniformInt(1, 20));
        break;
      }
    }
    const NearestPoints r = nearestPoints(span(a), span(b));
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.iterations, 20);
    separated += r.intersecting ? 0 : 1;
  }
  EXPECT_GT(separated, 4000);
}

TEST(Gjk, ExplicitHullFallbackAgreesWithGjk) {
  SceneGenerator gen(43);
  int intersecting = 0;
  for (int k = 0; k < 1000; ++k) {
    const Points a = gen.cloud(gen.uniformVector(-0.5, 0.5), 0.5, gen.uniformInt(1, 12));
    const Points b = gen.cloud(gen.uniformVector(-0.5, 0.5), 0.5, gen.uniformInt(1, 12));
    const NearestPoints fast = nearestPoints(span(a), span(b));
    const NearestPoints exact = nearestPointsByHull(span(a), span(b));
    EXPECT_TRUE(exact.converged);
    EXPECT_NEAR(exact.distance, fast.distance, 1e-12);
    if (fast.intersecting != exact.intersecting) {
      EXPECT_LT(std::max(fast.distance, exact.distance), 1e-12);
      continue;
    }
    if (fast.intersecting) {
      ++intersecting;
      // A point common to both hulls: its distance to each is zero.
      const Points common{exact.closest_a};
      EXPECT_TRUE(nearestPoints(span(common), span(a)).intersecting);
      EXPECT_TRUE(nearestPoints(span(common), span(b)).intersecting);
    } else {
      EXPECT_NEAR((exact.closest_a - fast.closest_a).norm(), 0.0, 1e-9);
      EXPECT_NEAR((exact.closest_b - fast.closest_b).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_GT(intersecting, 100);
}

}  // namespace
}  // namespace mrnav::collision::detail
