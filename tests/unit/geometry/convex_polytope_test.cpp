#include "geometry/convex_polytope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace mrnav::geometry {
namespace {

constexpr double kTol = 1e-9;

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vector3 point(double lo, double hi) {
    return Vector3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }
  Vector3 direction() {
    std::normal_distribution<double> normal(0.0, 1.0);
    Vector3 d(normal(rng_), normal(rng_), normal(rng_));
    while (d.norm() < 1e-6) {
      d = Vector3(normal(rng_), normal(rng_), normal(rng_));
    }
    return d.normalized();
  }
  /// Robot-like box around the origin (not necessarily centred).
  AlignedBox shape() {
    const Vector3 lo = point(-1.0, 0.0);
    return AlignedBox(lo, lo + point(0.05, 1.5));
  }
  ConvexPolytope polytope(int count) {
    Points vertices;
    for (int i = 0; i < count; ++i) {
      vertices.push_back(point(-1.0, 1.0));
    }
    return ConvexPolytope(vertices);
  }

 private:
  std::mt19937 rng_;
};

// Support-function containment: p in ConvexHull(V) implies d.p <= h_V(d) for every d.
bool supportContains(const ConvexPolytope& hull, const Vector3& p, Sampler& sampler,
                     int directions = 64) {
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3 e = Vector3::Unit(axis);
    if (e.dot(p) > hull.support(e) + kTol || -e.dot(p) > hull.support(-e) + kTol) {
      return false;
    }
  }
  for (int i = 0; i < directions; ++i) {
    const Vector3 d = sampler.direction();
    if (d.dot(p) > hull.support(d) + kTol) {
      return false;
    }
  }
  return true;
}

TEST(ConvexPolytope, RejectsEmptyVertexList) {
  EXPECT_THROW(ConvexPolytope(Points{}), std::invalid_argument);
}

TEST(ConvexPolytope, RejectsNonFiniteVertex) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ConvexPolytope(Points{Vector3::Zero(), Vector3(0, nan, 0)}), std::invalid_argument);
}

TEST(ConvexPolytope, BoxConstructorUsesTheEightCorners) {
  const AlignedBox box(Vector3(-1, -2, -3), Vector3(1, 2, 3));
  const ConvexPolytope poly(box);
  ASSERT_EQ(poly.vertices().size(), 8U);
  const auto corners = box.vertices();
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(poly.vertices()[i], corners[i]);
  }
  EXPECT_EQ(poly.boundingBox(), box);
}

TEST(ConvexPolytope, SupportAndMinAlongAreVertexExtremes) {
  const ConvexPolytope poly(Points{Vector3(0, 0, 0), Vector3(2, 1, 0), Vector3(-1, 3, 5)});
  EXPECT_DOUBLE_EQ(poly.support(Vector3::UnitX()), 2.0);
  EXPECT_DOUBLE_EQ(poly.minAlong(Vector3::UnitX()), -1.0);
  EXPECT_DOUBLE_EQ(poly.support(Vector3(0, 1, 1)), 8.0);
  EXPECT_DOUBLE_EQ(poly.minAlong(Vector3(0, 1, 1)), 0.0);
}

TEST(ConvexPolytope, BoundingBoxEnclosesEveryVertexTightly) {
  Sampler sampler(3);
  const ConvexPolytope poly = sampler.polytope(20);
  const AlignedBox box = poly.boundingBox();
  for (const Vector3& v : poly.vertices()) {
    EXPECT_TRUE(box.contains(v));
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_DOUBLE_EQ(box.max()[axis], poly.support(Vector3::Unit(axis)));
    EXPECT_DOUBLE_EQ(box.min()[axis], poly.minAlong(Vector3::Unit(axis)));
  }
}

TEST(ConvexPolytope, TranslatedShiftsSupportByDirectionDotOffset) {
  Sampler sampler(5);
  const ConvexPolytope poly = sampler.polytope(10);
  const Vector3 t(1.5, -2, 0.25);
  const ConvexPolytope moved = poly.translated(t);
  for (int i = 0; i < 20; ++i) {
    const Vector3 d = sampler.direction();
    EXPECT_NEAR(moved.support(d), poly.support(d) + d.dot(t), 1e-12);
  }
}

TEST(ConvexPolytope, InHalfSpaceRequiresEveryVertex) {
  const ConvexPolytope poly(AlignedBox(Vector3::Zero(), Vector3::Ones()));
  EXPECT_TRUE(poly.inHalfSpace(Hyperplane(Vector3::UnitX(), -1.0)));
  EXPECT_FALSE(poly.inHalfSpace(Hyperplane(Vector3::UnitX(), -0.9)));
  EXPECT_TRUE(poly.inHalfSpace(Hyperplane(Vector3::UnitX(), -0.9), 0.1 + 1e-12));
}

TEST(Sweep, BoxSweepHasSixteenVertices) {
  const AlignedBox shape(Vector3::Constant(-0.5), Vector3::Constant(0.5));
  EXPECT_EQ(sweep(shape, Vector3::Zero(), Vector3(3, 2, 1)).vertices().size(), 16U);
}

TEST(Sweep, StationaryBoxSweepDropsDuplicateVertices) {
  const AlignedBox shape(Vector3::Constant(-0.5), Vector3::Constant(0.5));
  const ConvexPolytope swept = sweep(shape, Vector3(1, 2, 3), Vector3(1, 2, 3));
  EXPECT_EQ(swept.vertices().size(), 8U);
  EXPECT_EQ(swept.boundingBox(), shape.translated(Vector3(1, 2, 3)));
}

TEST(Sweep, StationaryPolytopeSweepIsTheTranslatedShape) {
  Sampler sampler(17);
  const ConvexPolytope shape = sampler.polytope(7);
  const Vector3 a(0.5, 0.5, -1);
  EXPECT_EQ(sweep(shape, a, a).vertices(), shape.translated(a).vertices());
}

TEST(Sweep, RejectsNonFiniteSegment) {
  const double inf = std::numeric_limits<double>::infinity();
  const AlignedBox shape(Vector3::Constant(-0.5), Vector3::Constant(0.5));
  EXPECT_THROW((void)sweep(shape, Vector3::Zero(), Vector3(inf, 0, 0)), std::invalid_argument);
  EXPECT_THROW((void)sweep(ConvexPolytope(shape), Vector3(inf, 0, 0), Vector3::Zero()),
               std::invalid_argument);
}

TEST(Sweep, SupportIsMaxOfEndShapeSupports) {
  // App. A: the sweep is ConvexHull(R0 + a U R0 + b), whose support is the larger end support.
  Sampler sampler(23);
  for (int trial = 0; trial < 50; ++trial) {
    const AlignedBox box = sampler.shape();
    const ConvexPolytope shape = sampler.polytope(9);
    const Vector3 a = sampler.point(-5, 5);
    const Vector3 b = sampler.point(-5, 5);
    const ConvexPolytope box_swept = sweep(box, a, b);
    const ConvexPolytope shape_swept = sweep(shape, a, b);
    const ConvexPolytope box_poly(box);
    for (int i = 0; i < 20; ++i) {
      const Vector3 d = sampler.direction();
      EXPECT_NEAR(box_swept.support(d),
                  std::max(box_poly.support(d) + d.dot(a), box_poly.support(d) + d.dot(b)), 1e-12);
      EXPECT_NEAR(shape_swept.support(d),
                  std::max(shape.support(d) + d.dot(a), shape.support(d) + d.dot(b)), 1e-12);
    }
  }
}

TEST(Sweep, ContainsBothEndShapesAndEveryIntermediateShape) {
  Sampler sampler(29);
  for (int trial = 0; trial < 40; ++trial) {
    const AlignedBox box = sampler.shape();
    const Vector3 a = sampler.point(-5, 5);
    const Vector3 b = sampler.point(-5, 5);
    const ConvexPolytope swept = sweep(box, a, b);
    for (const double s : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0}) {
      const Vector3 position = (1.0 - s) * a + s * b;
      for (const Vector3& v : box.vertices()) {
        EXPECT_TRUE(supportContains(swept, v + position, sampler)) << "s = " << s;
      }
      // Random interior points of the intermediate shape too.
      const Vector3 inside = box.min() + box.size().cwiseProduct(sampler.point(0, 1));
      EXPECT_TRUE(supportContains(swept, inside + position, sampler));
    }
  }
}

TEST(Sweep, ExcludesPointsBeyondTheSegment) {
  const AlignedBox shape(Vector3::Constant(-0.5), Vector3::Constant(0.5));
  const ConvexPolytope swept = sweep(shape, Vector3::Zero(), Vector3(4, 0, 0));
  Sampler sampler(31);
  EXPECT_FALSE(supportContains(swept, Vector3(4.6, 0, 0), sampler));
  EXPECT_FALSE(supportContains(swept, Vector3(2, 0.6, 0), sampler));
  EXPECT_TRUE(supportContains(swept, Vector3(2, 0.5, 0.5), sampler));
}

TEST(Buffering, PositionInBufferedHalfSpaceKeepsShapeInOriginal) {
  Sampler sampler(41);
  for (int trial = 0; trial < 200; ++trial) {
    const Hyperplane h(sampler.direction(), sampler.uniform(-2, 2));
    const AlignedBox box = sampler.shape();
    const Hyperplane buffered = bufferBy(h, box);
    for (int i = 0; i < 20; ++i) {
      const Vector3 p = sampler.point(-4, 4);
      const ConvexPolytope placed = ConvexPolytope(box).translated(p);
      if (buffered.inHalfSpace(p)) {
        EXPECT_TRUE(placed.inHalfSpace(h, kTol));
      } else {
        // Buffering is exact, not merely conservative.
        EXPECT_FALSE(placed.inHalfSpace(h, -kTol));
      }
    }
  }
}

TEST(Buffering, BufferedPlaneIsTight) {
  Sampler sampler(43);
  for (int trial = 0; trial < 200; ++trial) {
    const Hyperplane h(sampler.direction(), sampler.uniform(-2, 2));
    const AlignedBox box = sampler.shape();
    const Hyperplane buffered = bufferBy(h, box);
    EXPECT_EQ(buffered.normal(), h.normal());
    // Project a random point onto the buffered plane: the shape there touches the original plane.
    const Vector3 q = sampler.point(-4, 4);
    const Vector3 p = q - buffered.signedDistance(q) * buffered.normal();
    double worst = -std::numeric_limits<double>::infinity();
    for (const Vector3& v : box.vertices()) {
      worst = std::max(worst, h.signedDistance(v + p));
    }
    EXPECT_NEAR(worst, 0.0, kTol);
  }
}

TEST(Buffering, BoxAndPolytopeOverloadsAgree) {
  Sampler sampler(47);
  for (int trial = 0; trial < 100; ++trial) {
    const Hyperplane h(sampler.direction(), sampler.uniform(-2, 2));
    const AlignedBox box = sampler.shape();
    const Hyperplane from_box = bufferBy(h, box);
    const Hyperplane from_poly = bufferBy(h, ConvexPolytope(box));
    EXPECT_EQ(from_box.normal(), from_poly.normal());
    EXPECT_NEAR(from_box.offset(), from_poly.offset(), 1e-12);
  }
}

TEST(Buffering, OffsetGrowsBySupportOfShape) {
  const Hyperplane h(Vector3::UnitZ(), -3.0);  // z <= 3
  const AlignedBox shape(Vector3(-1, -1, -0.5), Vector3(1, 1, 0.25));
  EXPECT_DOUBLE_EQ(bufferBy(h, shape).offset(), -2.75);  // p_z <= 2.75
}

TEST(ShrinkWorkspace, BoxWorkspaceKeepsShapeInside) {
  Sampler sampler(53);
  const AlignedBox workspace(Vector3(-5, -5, 0), Vector3(5, 5, 3));
  for (int trial = 0; trial < 50; ++trial) {
    const AlignedBox shape = sampler.shape();
    const AlignedBox shrunk = shrinkWorkspace(workspace, shape);
    EXPECT_TRUE(workspace.contains(shape.translated(shrunk.min())));
    EXPECT_TRUE(workspace.contains(shape.translated(shrunk.max())));
    const Vector3 inside = shrunk.min() + shrunk.size().cwiseProduct(sampler.point(0, 1));
    EXPECT_TRUE(workspace.contains(shape.translated(inside)));
  }
}

TEST(ShrinkWorkspace, RejectsShapeThatDoesNotFit) {
  const AlignedBox workspace(Vector3::Zero(), Vector3(1, 1, 1));
  const AlignedBox shape(Vector3(-0.6, -0.1, -0.1), Vector3(0.6, 0.1, 0.1));
  EXPECT_THROW((void)shrinkWorkspace(workspace, shape), std::invalid_argument);
}

TEST(ShrinkWorkspace, HalfSpaceFormMatchesBoxForm) {
  Sampler sampler(59);
  const AlignedBox workspace(Vector3(-5, -4, 0), Vector3(5, 4, 3));
  for (int trial = 0; trial < 30; ++trial) {
    const AlignedBox shape = sampler.shape();
    const AlignedBox shrunk_box = shrinkWorkspace(workspace, shape);
    const HalfSpacePolytope shrunk =
        shrinkWorkspace(toHalfSpaces(workspace), ConvexPolytope(shape));
    ASSERT_EQ(shrunk.faces.size(), 6U);
    for (int i = 0; i < 50; ++i) {
      const Vector3 p = sampler.point(-6, 6);
      const bool in_box = shrunk_box.contains(p);
      if (shrunk_box.distance(p) > kTol || in_box) {
        EXPECT_EQ(shrunk.contains(p, kTol), in_box);
      }
      if (shrunk.contains(p)) {
        for (const Vector3& v : shape.vertices()) {
          EXPECT_TRUE(toHalfSpaces(workspace).contains(v + p, kTol));
        }
      }
    }
  }
}

TEST(ToHalfSpaces, ContainsExactlyTheBox) {
  Sampler sampler(61);
  const AlignedBox box(Vector3(-1, 0, 2), Vector3(3, 0.5, 4));
  const HalfSpacePolytope faces = toHalfSpaces(box);
  ASSERT_EQ(faces.faces.size(), 6U);
  for (const Hyperplane& face : faces.faces) {
    EXPECT_NEAR(face.normal().norm(), 1.0, 1e-15);
  }
  for (const Vector3& v : box.vertices()) {
    EXPECT_TRUE(faces.contains(v));
  }
  for (int i = 0; i < 500; ++i) {
    const Vector3 p = sampler.point(-2, 5);
    EXPECT_EQ(faces.contains(p), box.contains(p));
  }
}

}  // namespace
}  // namespace mrnav::geometry
