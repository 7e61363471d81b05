#include "geometry/hyperplane.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

namespace mrnav::geometry {
namespace {

TEST(Hyperplane, DefaultIsUnitXThroughOrigin) {
  const Hyperplane h;
  EXPECT_EQ(h.normal(), Vector3::UnitX());
  EXPECT_EQ(h.offset(), 0.0);
}

TEST(Hyperplane, NormalisesNormalAndOffset) {
  const Hyperplane h(Vector3(0, 3, 4), 10.0);
  EXPECT_NEAR(h.normal().norm(), 1.0, 1e-15);
  EXPECT_TRUE(h.normal().isApprox(Vector3(0, 0.6, 0.8)));
  EXPECT_DOUBLE_EQ(h.offset(), 2.0);
}

TEST(Hyperplane, RejectsZeroNormal) {
  EXPECT_THROW(Hyperplane(Vector3::Zero(), 1.0), std::invalid_argument);
  EXPECT_THROW(Hyperplane(Vector3::Constant(1e-15), 1.0), std::invalid_argument);
}

TEST(Hyperplane, RejectsNonFiniteCoefficients) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Hyperplane(Vector3(nan, 0, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(Hyperplane(Vector3(0, 0, 1), inf), std::invalid_argument);
  EXPECT_THROW(Hyperplane::throughPoint(Vector3::UnitZ(), Vector3(0, nan, 0)),
               std::invalid_argument);
}

TEST(Hyperplane, SignedDistanceIsEuclideanDistance) {
  const Hyperplane h(Vector3(0, 0, 2), -2.0);  // z <= 1
  EXPECT_DOUBLE_EQ(h.signedDistance(Vector3(5, 5, 3)), 2.0);
  EXPECT_DOUBLE_EQ(h.signedDistance(Vector3(5, 5, 0)), -1.0);
  EXPECT_TRUE(h.inHalfSpace(Vector3(0, 0, 1)));
  EXPECT_FALSE(h.inHalfSpace(Vector3(0, 0, 1.1)));
  EXPECT_TRUE(h.inHalfSpace(Vector3(0, 0, 1.1), 0.2));
}

TEST(Hyperplane, ThroughPointContainsThePoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 n(uniform(rng), uniform(rng), uniform(rng));
    const Vector3 p(uniform(rng), uniform(rng), uniform(rng));
    const Hyperplane h = Hyperplane::throughPoint(n, p);
    EXPECT_NEAR(h.signedDistance(p), 0.0, 1e-12);
    EXPECT_GT(h.signedDistance(p + h.normal()), 0.0);
  }
}

TEST(Hyperplane, FlippedKeepsPlaneAndSwapsSides) {
  const Hyperplane h(Vector3(1, 2, 2), 3.0);
  const Hyperplane f = h.flipped();
  const Vector3 p(0.3, -2, 7);
  EXPECT_DOUBLE_EQ(f.signedDistance(p), -h.signedDistance(p));
  EXPECT_EQ(f.flipped(), h);
}

TEST(Hyperplane, ShiftedByPositiveDistanceGrowsHalfSpace) {
  const Hyperplane h(Vector3::UnitZ(), -1.0);  // z <= 1
  const Hyperplane grown = h.shifted(0.5);     // z <= 1.5
  EXPECT_TRUE(grown.inHalfSpace(Vector3(0, 0, 1.5)));
  EXPECT_FALSE(grown.inHalfSpace(Vector3(0, 0, 1.5001)));
  EXPECT_EQ(grown.normal(), h.normal());
  EXPECT_DOUBLE_EQ(h.shifted(-0.5).offset(), -0.5);
}

TEST(HalfSpacePolytope, EmptyFaceListContainsEverything) {
  const HalfSpacePolytope all;
  EXPECT_TRUE(all.contains(Vector3(1e9, -1e9, 3)));
}

TEST(HalfSpacePolytope, ContainsOnlyPointsInsideEveryFace) {
  HalfSpacePolytope slab;
  slab.faces.emplace_back(Vector3::UnitZ(), -1.0);   // z <= 1
  slab.faces.emplace_back(-Vector3::UnitZ(), -1.0);  // z >= -1
  EXPECT_TRUE(slab.contains(Vector3(100, 3, 0.5)));
  EXPECT_FALSE(slab.contains(Vector3(0, 0, 1.5)));
  EXPECT_FALSE(slab.contains(Vector3(0, 0, -1.5)));
  EXPECT_TRUE(slab.contains(Vector3(0, 0, -1.5), 0.5));
}

}  // namespace
}  // namespace mrnav::geometry
