#include "map/convex_distance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "test_maps.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;
using geometry::ConvexPolytope;
using testing_support::uniform;

AlignedBox randomBox(std::mt19937_64& rng) {
  const Vector3 center(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
  const Vector3 size(uniform(rng, 0, 2), uniform(rng, 0, 2), uniform(rng, 0, 2));
  return AlignedBox::fromCenterSize(center, size);
}

ConvexPolytope randomPolytope(std::mt19937_64& rng, int count) {
  const Vector3 center(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -4, 4));
  Points vertices;
  for (int i = 0; i < count; ++i) {
    vertices.push_back(center + Vector3(uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5),
                                        uniform(rng, -1.5, 1.5)));
  }
  return ConvexPolytope(vertices);
}

Vector3 project(const AlignedBox& box, const Vector3& p) {
  return p.cwiseMax(box.min()).cwiseMin(box.max());
}

/// Upper bound: Frank-Wolfe on the hull weights of min_y dist(y, box)^2 (feasible iterates).
double frankWolfeUpperBound(const AlignedBox& box, const Points& v) {
  std::vector<double> w(v.size(), 1.0 / static_cast<double>(v.size()));
  double best = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 20000; ++iteration) {
    Vector3 y = Vector3::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) {
      y += w[i] * v[i];
    }
    const Vector3 gradient = y - project(box, y);
    best = std::min(best, gradient.norm());
    std::size_t s = 0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (gradient.dot(v[i]) < gradient.dot(v[s])) {
        s = i;
      }
    }
    const double step = 2.0 / (iteration + 2.0);
    for (double& wi : w) {
      wi *= 1.0 - step;
    }
    w[s] += step;
  }
  return best;
}

/// Lower bound: max over sampled unit directions n of the separation min_hull n.y - max_box n.x.
double separationLowerBound(const AlignedBox& box, const ConvexPolytope& shape,
                            std::mt19937_64& rng) {
  double best = 0.0;
  for (int i = 0; i < 20000; ++i) {
    Vector3 n(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    if (n.norm() < 1e-3) {
      continue;
    }
    n.normalize();
    const double box_max = n.cwiseAbs().dot(0.5 * box.size()) + n.dot(box.center());
    best = std::max(best, shape.minAlong(n) - box_max);
  }
  return best;
}

TEST(ConvexDistance, PointMatchesBoxPointDistance) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 2000; ++i) {
    const AlignedBox box = randomBox(rng);
    const Vector3 p(uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -5, 5));
    EXPECT_NEAR(boxPolytopeDistance(box, ConvexPolytope(Points{p})), box.distance(p), 1e-9);
  }
}

TEST(ConvexDistance, BoxMatchesBoxBoxDistance) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 2000; ++i) {
    const AlignedBox a = randomBox(rng);
    const AlignedBox b = randomBox(rng).translated(Vector3(uniform(rng, -3, 3), 0, 0));
    EXPECT_NEAR(boxPolytopeDistance(a, ConvexPolytope(b)), a.distance(b), 1e-9) << i;
  }
}

TEST(ConvexDistance, SegmentMatchesSampledMinimum) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 300; ++i) {
    const AlignedBox box = randomBox(rng);
    const ConvexPolytope segment = randomPolytope(rng, 2);
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 20000; ++k) {
      const double t = k / 20000.0;
      sampled = std::min(sampled,
                         box.distance((1 - t) * segment.vertices()[0] + t * segment.vertices()[1]));
    }
    const double d = boxPolytopeDistance(box, segment);
    EXPECT_LE(d, sampled + 1e-9);
    EXPECT_GE(d, sampled - 1e-3);
  }
}

TEST(ConvexDistance, PolytopesLieBetweenIndependentBounds) {
  std::mt19937_64 rng(4);
  int separated = 0;
  for (int i = 0; i < 200; ++i) {
    const AlignedBox box = randomBox(rng);
    const ConvexPolytope shape = randomPolytope(rng, 3 + i % 14);
    const double d = boxPolytopeDistance(box, shape);
    const double upper = frankWolfeUpperBound(box, shape.vertices());
    const double lower = separationLowerBound(box, shape, rng);
    EXPECT_LE(d, upper + 1e-9) << i;
    EXPECT_GE(d, lower - 1e-9) << i;
    // Frank-Wolfe converges slowly in the distance near contact.
    EXPECT_NEAR(d, upper, d > 0.5 ? 2e-3 : 5e-2) << i;
    separated += d > 0 ? 1 : 0;
  }
  EXPECT_GT(separated, 100);
}

TEST(ConvexDistance, ContainedAndOverlappingShapesHaveZeroDistance) {
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  EXPECT_EQ(boxPolytopeDistance(box, ConvexPolytope(Points{Vector3::Constant(0.5)})), 0.0);
  const ConvexPolytope big(AlignedBox(Vector3::Constant(-1), Vector3::Constant(2)));
  EXPECT_EQ(boxPolytopeDistance(box, big), 0.0);
  const ConvexPolytope crossing(Points{Vector3(-1, 0.5, 0.5), Vector3(2, 0.5, 0.5)});
  EXPECT_NEAR(boxPolytopeDistance(box, crossing), 0.0, 1e-12);
  const ConvexPolytope tetra(
      Points{Vector3(0.5, 0.5, -1), Vector3(-3, -3, 3), Vector3(4, -3, 3), Vector3(0.5, 4, 3)});
  EXPECT_NEAR(boxPolytopeDistance(box, tetra), 0.0, 1e-12);
}

TEST(ConvexDistance, DegenerateShapesWork) {
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  // Repeated and coplanar vertices.
  const ConvexPolytope flat(Points{Vector3(3, 0, 0), Vector3(3, 0, 0), Vector3(3, 1, 0),
                                   Vector3(4, 1, 0), Vector3(3, 1, 0)});
  EXPECT_NEAR(boxPolytopeDistance(box, flat), 2.0, 1e-9);
  const ConvexPolytope collinear(Points{Vector3(2, 2, 2), Vector3(3, 3, 3), Vector3(4, 4, 4)});
  EXPECT_NEAR(boxPolytopeDistance(box, collinear), std::sqrt(3.0), 1e-9);
}

TEST(ConvexDistance, WithinDistanceAgreesWithDistance) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 3000; ++i) {
    const AlignedBox box = randomBox(rng);
    const ConvexPolytope shape = randomPolytope(rng, 1 + i % 16);
    const double d = boxPolytopeDistance(box, shape);
    const double threshold = uniform(rng, 0, 6);
    if (std::abs(d - threshold) > 1e-8) {
      EXPECT_EQ(isWithinDistance(box, shape, threshold), d <= threshold) << i;
    }
  }
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  const ConvexPolytope point(Points{Vector3(3, 0.5, 0.5)});
  EXPECT_TRUE(isWithinDistance(box, point, 2.0));
  EXPECT_FALSE(isWithinDistance(box, point, 1.999));
  EXPECT_FALSE(isWithinDistance(box, point, -1.0));
}

TEST(ConvexDistance, WithinDistanceIsExactWhereVerticesAndBoundingBoxDoNotDecide) {
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  // Vertices 2 m away, bounding box overlapping the box: only the GJK query decides.
  const ConvexPolytope diagonal(Points{Vector3(3, 0, 0.5), Vector3(0, 3, 0.5)});
  const double d = std::sqrt(0.5);
  EXPECT_NEAR(boxPolytopeDistance(box, diagonal), d, 1e-12);
  EXPECT_TRUE(isWithinDistance(box, diagonal, d));
  EXPECT_FALSE(isWithinDistance(box, diagonal, d - 1e-6));
  // Vertices 5 m away, bounding box exactly 1 m away.
  const ConvexPolytope beside(Points{Vector3(-5, 2, 0.5), Vector3(5, 2, 0.5)});
  EXPECT_TRUE(isWithinDistance(box, beside, 1.0));
  EXPECT_FALSE(isWithinDistance(box, beside, 1.0 - 1e-6));
}

TEST(ConvexDistance, RejectsEmptyShapes) {
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  EXPECT_THROW((void)boxPolytopeDistance(box, ConvexPolytope()), std::invalid_argument);
  EXPECT_THROW((void)isWithinDistance(box, ConvexPolytope(), 1.0), std::invalid_argument);
  EXPECT_THROW((void)isWithinDistance(box, ConvexPolytope(Points{Vector3::Zero()}), std::nan("")),
               std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::map
