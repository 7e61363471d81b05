#include "geometry/aligned_box.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace mrnav::geometry {
namespace {

TEST(AlignedBox, DefaultIsDegeneratePointAtOrigin) {
  const AlignedBox box;
  EXPECT_EQ(box.min(), Vector3::Zero());
  EXPECT_EQ(box.max(), Vector3::Zero());
  EXPECT_DOUBLE_EQ(box.volume(), 0.0);
}

TEST(AlignedBox, AroundIsTheSmallestBoxContainingThePoints) {
  const Points points{Vector3(1, -2, 0.5), Vector3(-1, 3, 0), Vector3(0, 0, 2)};
  const AlignedBox box = AlignedBox::around(points);
  EXPECT_EQ(box, AlignedBox(Vector3(-1, -2, 0), Vector3(1, 3, 2)));
  for (const Vector3& q : points) {
    EXPECT_TRUE(box.contains(q));
  }
  EXPECT_EQ(AlignedBox::around(Points{}), AlignedBox());
  EXPECT_EQ(AlignedBox::around(Points{Vector3(4, 5, 6)}),
            AlignedBox(Vector3(4, 5, 6), Vector3(4, 5, 6)));
}

TEST(AlignedBox, RejectsInvertedBox) {
  EXPECT_THROW(AlignedBox(Vector3(0, 0, 1), Vector3(1, 1, 0)), std::invalid_argument);
}

TEST(AlignedBox, RejectsNonFiniteCorners) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(AlignedBox(Vector3(nan, 0, 0), Vector3(1, 1, 1)), std::invalid_argument);
  EXPECT_THROW(AlignedBox(Vector3(0, 0, 0), Vector3(1, inf, 1)), std::invalid_argument);
}

TEST(AlignedBox, AcceptsFlatBox) {
  const AlignedBox box(Vector3(0, 0, 1), Vector3(1, 1, 1));
  EXPECT_DOUBLE_EQ(box.volume(), 0.0);
}

TEST(AlignedBox, FromCenterSizeRejectsNegativeSize) {
  EXPECT_THROW(AlignedBox::fromCenterSize(Vector3::Zero(), Vector3(1, -0.1, 1)),
               std::invalid_argument);
}

TEST(AlignedBox, FromCenterSizeRoundTripsCenterAndSize) {
  const AlignedBox box = AlignedBox::fromCenterSize(Vector3(1, -2, 3), Vector3(0.5, 1, 2));
  EXPECT_TRUE(box.center().isApprox(Vector3(1, -2, 3)));
  EXPECT_TRUE(box.size().isApprox(Vector3(0.5, 1, 2)));
  EXPECT_DOUBLE_EQ(box.volume(), 1.0);
}

TEST(AlignedBox, VerticesFollowBitPerAxisConvention) {
  const AlignedBox box(Vector3(-1, -2, -3), Vector3(1, 2, 3));
  const auto corners = box.vertices();
  for (int index = 0; index < 8; ++index) {
    for (int axis = 0; axis < 3; ++axis) {
      const double expected = ((index >> axis) & 1) != 0 ? box.max()[axis] : box.min()[axis];
      EXPECT_EQ(corners[static_cast<std::size_t>(index)][axis], expected);
    }
  }
}

TEST(AlignedBox, ContainsPointsOnItsBoundary) {
  const AlignedBox box(Vector3::Zero(), Vector3::Ones());
  EXPECT_TRUE(box.contains(Vector3(1, 0.5, 0)));
  EXPECT_TRUE(box.contains(Vector3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(box.contains(Vector3(1.0 + 1e-12, 0.5, 0.5)));
}

TEST(AlignedBox, ContainsNestedBoxButNotOverlappingOne) {
  const AlignedBox outer(Vector3::Zero(), Vector3::Constant(4));
  EXPECT_TRUE(outer.contains(AlignedBox(Vector3::Ones(), Vector3::Constant(4))));
  EXPECT_FALSE(outer.contains(AlignedBox(Vector3::Ones(), Vector3::Constant(5))));
}

TEST(AlignedBox, TouchingBoxesIntersect) {
  const AlignedBox a(Vector3::Zero(), Vector3::Ones());
  const AlignedBox b(Vector3(1, 0, 0), Vector3(2, 1, 1));
  EXPECT_TRUE(a.intersects(b));
  EXPECT_TRUE(b.intersects(a));
  EXPECT_DOUBLE_EQ(a.distance(b), 0.0);
}

TEST(AlignedBox, SeparatedBoxesDoNotIntersect) {
  const AlignedBox a(Vector3::Zero(), Vector3::Ones());
  const AlignedBox b(Vector3(1.5, 0, 0), Vector3(2, 1, 1));
  EXPECT_FALSE(a.intersects(b));
}

TEST(AlignedBox, DistanceBetweenBoxesIsNormOfAxisGaps) {
  const AlignedBox a(Vector3::Zero(), Vector3::Ones());
  const AlignedBox b(Vector3(4, 5, 0.5), Vector3(6, 7, 3));
  EXPECT_DOUBLE_EQ(a.distance(b), 5.0);
  EXPECT_DOUBLE_EQ(b.distance(a), 5.0);
  // Bit for bit in either order (RLSS's teammate planes rely on it: both robots of a pair
  // must agree whether the other lies within r~).
  const AlignedBox c(Vector3(0.1, -0.3, 0.7), Vector3(0.3, -0.1, 0.9));
  const AlignedBox d(Vector3(1.0 / 3.0, 0.2, -0.4), Vector3(0.9, 0.7, 0.2));
  EXPECT_EQ(c.distance(d), d.distance(c));
}

TEST(AlignedBox, DistanceToPointMatchesClampedPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  const AlignedBox box(Vector3(-1, -0.5, 0), Vector3(1, 0.5, 2));
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 p(uniform(rng), uniform(rng), uniform(rng));
    const Vector3 closest = p.cwiseMax(box.min()).cwiseMin(box.max());
    EXPECT_NEAR(box.distance(p), (p - closest).norm(), 1e-12);
    EXPECT_EQ(box.distance(p) == 0.0, box.contains(p));
  }
}

TEST(AlignedBox, TranslatedMovesBothCorners) {
  const AlignedBox box = AlignedBox(Vector3::Zero(), Vector3::Ones()).translated(Vector3(1, 2, 3));
  EXPECT_EQ(box.min(), Vector3(1, 2, 3));
  EXPECT_EQ(box.max(), Vector3(2, 3, 4));
}

TEST(AlignedBox, InflatedGrowsEverySide) {
  const AlignedBox box = AlignedBox(Vector3::Zero(), Vector3::Ones()).inflated(0.25);
  EXPECT_TRUE(box.min().isApprox(Vector3::Constant(-0.25)));
  EXPECT_TRUE(box.max().isApprox(Vector3::Constant(1.25)));
}

TEST(AlignedBox, InflatedWithNegativeMarginShrinks) {
  const AlignedBox box = AlignedBox(Vector3::Zero(), Vector3(2, 4, 6)).inflated(-1.0);
  EXPECT_TRUE(box.min().isApprox(Vector3(1, 1, 1)));
  EXPECT_TRUE(box.max().isApprox(Vector3(1, 3, 5)));
}

TEST(AlignedBox, InflatedRejectsMarginThatInvertsTheBox) {
  EXPECT_THROW((void)AlignedBox(Vector3::Zero(), Vector3(2, 4, 6)).inflated(-1.01),
               std::invalid_argument);
}

TEST(AlignedBox, MergedIsSmallestBoxContainingBoth) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  const AlignedBox b(Vector3(-1, 0.5, 2), Vector3(0.5, 3, 4));
  const AlignedBox m = a.merged(b);
  EXPECT_TRUE(m.contains(a));
  EXPECT_TRUE(m.contains(b));
  EXPECT_EQ(m, AlignedBox(Vector3(-1, 0, 0), Vector3(1, 3, 4)));
}

}  // namespace
}  // namespace mrnav::geometry
