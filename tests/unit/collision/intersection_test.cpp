#include "collision/intersection.hpp"

#include "reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mrnav::collision {
namespace {

using geometry::AlignedBox;
using geometry::ConvexPolytope;
using test::SceneGenerator;
using test::SweptBox;

TEST(Intersection, BoxBoxMatchesTheAnalyticDistance) {
  SceneGenerator gen(31);
  for (int k = 0; k < 2000; ++k) {
    const AlignedBox a = gen.box(gen.uniformVector(-1, 1), 0.1, 1.0);
    const AlignedBox b = gen.box(gen.uniformVector(-1, 1), 0.1, 1.0);
    const DistanceResult d = distance(a, b);
    EXPECT_DOUBLE_EQ(d.distance, test::boxBoxDistance(a, b));
    EXPECT_NEAR((d.closest_a - d.closest_b).norm(), d.distance, 1e-12);
    EXPECT_EQ(intersects(a, b), a.intersects(b));
    EXPECT_EQ(intersects(a, b, 0.1), d.distance <= 0.1);
    EXPECT_NEAR(a.distance(d.closest_a), 0.0, 1e-12);
    EXPECT_NEAR(b.distance(d.closest_b), 0.0, 1e-12);
    // The polytope path (GJK) agrees with the analytic one.
    EXPECT_NEAR(distance(ConvexPolytope(a), ConvexPolytope(b)).distance, d.distance, 1e-12);
    EXPECT_NEAR(signedDistance(ConvexPolytope(a), ConvexPolytope(b)), signedDistance(a, b), 1e-12);
  }
}

TEST(Intersection, TouchingBoxesIntersect) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  for (const Vector3& offset :
       {Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(1, 1, 1), Vector3(0, 0, -1)}) {
    const AlignedBox b = a.translated(offset);
    EXPECT_TRUE(intersects(a, b));
    EXPECT_TRUE(intersects(ConvexPolytope(a), ConvexPolytope(b)));
    EXPECT_TRUE(intersects(a, ConvexPolytope(b)));
    EXPECT_TRUE(intersects(ConvexPolytope(a), b));
    EXPECT_EQ(distance(ConvexPolytope(a), b).distance, 0.0);
    EXPECT_NEAR(signedDistance(ConvexPolytope(a), b), 0.0, 1e-12);
    EXPECT_FALSE(intersects(a, b.translated(Vector3(1e-9, 1e-9, 1e-9).cwiseProduct(offset))));
    EXPECT_FALSE(intersects(ConvexPolytope(a),
                            b.translated(Vector3(1e-9, 1e-9, 1e-9).cwiseProduct(offset))));
  }
}

TEST(Intersection, SweptBoxVsBoxMatchesTheSweepParameterMinimum) {
  SceneGenerator gen(32);
  for (int k = 0; k < 1000; ++k) {
    const AlignedBox box = gen.box(gen.uniformVector(-1, 1), 0.1, 1.0);
    const SweptBox swept = gen.sweptBox(gen.uniformVector(-1.5, 1.5), 0.1, 0.5, 0.3, 1.5);
    const ConvexPolytope region = swept.polytope();
    const double expected = test::sweptBoxDistance(swept, box);
    const DistanceResult d = distance(region, box);
    EXPECT_NEAR(d.distance, expected, 1e-9);
    EXPECT_NEAR(distance(box, region).distance, d.distance, 1e-15);
    if (expected > 1e-6) {
      EXPECT_FALSE(intersects(region, box));
      EXPECT_FALSE(d.intersecting);
      EXPECT_NEAR(signedDistance(region, box), expected, 1e-9);
    } else if (expected == 0.0) {
      EXPECT_TRUE(intersects(region, box));
      EXPECT_TRUE(intersects(box, region));
      EXPECT_LE(signedDistance(region, box), 1e-12);
    }
    EXPECT_EQ(intersects(region, box, 0.2), expected <= 0.2) << expected;
  }
}

TEST(Intersection, SweptVsSweptMatchesTheParametricMinimum) {
  SceneGenerator gen(33);
  for (int k = 0; k < 300; ++k) {
    const SweptBox p = gen.sweptBox(gen.uniformVector(-1.5, 1.5), 0.1, 0.5, 0.3, 1.5);
    const SweptBox q = gen.sweptBox(gen.uniformVector(-1.5, 1.5), 0.1, 0.5, 0.3, 1.5);
    const double expected = test::sweptSweptDistance(p, q);
    EXPECT_NEAR(distance(p.polytope(), q.polytope()).distance, expected, 1e-8);
    if (expected > 1e-6) {
      EXPECT_FALSE(intersects(p.polytope(), q.polytope()));
    } else if (expected == 0.0) {
      EXPECT_TRUE(intersects(p.polytope(), q.polytope()));
    }
  }
}

TEST(Intersection, PointCloudDistanceMatchesBruteForce) {
  SceneGenerator gen(34);
  for (int k = 0; k < 300; ++k) {
    const ConvexPolytope a(gen.cloud(gen.uniformVector(-1, 1), 0.6, gen.uniformInt(1, 12)));
    const ConvexPolytope b(gen.cloud(gen.uniformVector(-1, 1), 0.6, gen.uniformInt(1, 12)));
    const DistanceResult d = distance(a, b);
    if (d.intersecting) {
      EXPECT_TRUE(intersects(a, b));
      EXPECT_EQ(d.closest_a, d.closest_b);
      continue;
    }
    EXPECT_NEAR(d.distance, test::bruteForceDistance(a.vertices(), b.vertices()), 1e-12);
    EXPECT_NEAR((d.closest_a - d.closest_b).norm(), d.distance, 1e-15);
    EXPECT_EQ(intersects(a, b), false);
    EXPECT_EQ(intersects(a, b, d.distance * (1.0 + 1e-9)), true);
    EXPECT_EQ(intersects(a, b, d.distance * (1.0 - 1e-9)), false);
  }
}

TEST(Intersection, OverlappingBoxesHaveTheAnalyticPenetrationDepth) {
  SceneGenerator gen(35);
  int overlapping = 0;
  for (int k = 0; k < 500; ++k) {
    const AlignedBox a = gen.box(gen.uniformVector(-0.3, 0.3), 0.2, 1.0);
    const AlignedBox b = gen.box(gen.uniformVector(-0.3, 0.3), 0.2, 1.0);
    const double analytic = signedDistance(a, b);
    if (analytic >= 0.0) {
      continue;
    }
    ++overlapping;
    EXPECT_NEAR(signedDistance(ConvexPolytope(a), ConvexPolytope(b)), analytic, 1e-12);
    EXPECT_NEAR(signedDistance(a, ConvexPolytope(b)), analytic, 1e-12);
  }
  EXPECT_GT(overlapping, 100);
}

TEST(Intersection, FclAgreesWithTheExactQueries) {
  SceneGenerator gen(36);
  int collisions = 0;
  int separations = 0;
  for (int k = 0; k < 1000; ++k) {
    const AlignedBox box = gen.box(gen.uniformVector(-0.5, 0.5), 0.1, 1.0);
    const SweptBox swept = gen.sweptBox(gen.uniformVector(-1.2, 1.2), 0.1, 0.5, 0.3, 1.5);
    const ConvexPolytope region = swept.polytope();
    const FclShape fcl_box(box);
    const FclShape fcl_region(region);
    const double exact = signedDistance(region, box);
    if (std::abs(exact) < 1e-4) {
      continue;  // FCL's tolerances do not resolve near-contact
    }
    (exact > 0.0 ? separations : collisions) += 1;
    EXPECT_EQ(fclIntersects(fcl_region, fcl_box), intersects(region, box)) << exact;
    EXPECT_EQ(fclIntersects(fcl_box, FclShape(box.translated(Vector3(0.01, 0, 0)))), true);
    const DistanceResult fd = fclDistance(fcl_region, fcl_box);
    EXPECT_NEAR(fd.distance, std::max(exact, 0.0), 1e-6);
    if (exact > 0.0) {
      EXPECT_NEAR((fd.closest_a - fd.closest_b).norm(), exact, 1e-6);
    } else {
      EXPECT_NEAR(fclSignedDistance(fcl_region, fcl_box), exact, 1e-4);
    }
    const FclShape fcl_box_polytope{ConvexPolytope(box)};
    EXPECT_NEAR(fclDistance(fcl_box_polytope, fcl_box).distance, 0.0, 1e-12);
    EXPECT_NEAR(fclDistance(fcl_region, fcl_box_polytope).distance, std::max(exact, 0.0), 1e-6);
  }
  EXPECT_GT(collisions, 50);
  EXPECT_GT(separations, 100);
}

TEST(Intersection, FclHandlesFlatAndDegeneratePolytopes) {
  const ConvexPolytope square(
      Points{Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(0, 1, 0)});
  const ConvexPolytope segment(Points{Vector3(0, 0, 1), Vector3(1, 1, 1)});
  const ConvexPolytope point(Points{Vector3(0.5, 0.5, -2)});
  EXPECT_NEAR(fclDistance(FclShape(square), FclShape(segment)).distance, 1.0, 1e-6);
  EXPECT_NEAR(fclDistance(FclShape(square), FclShape(point)).distance, 2.0, 1e-6);
  EXPECT_NEAR(distance(square, segment).distance, 1.0, 1e-15);
  EXPECT_NEAR(distance(square, point).distance, 2.0, 1e-15);
  const AlignedBox crossing(Vector3(0.4, 0.4, -0.5), Vector3(0.6, 0.6, 0.5));
  EXPECT_TRUE(intersects(square, crossing));
  EXPECT_TRUE(fclIntersects(FclShape(square), FclShape(crossing)));
}

}  // namespace
}  // namespace mrnav::collision
