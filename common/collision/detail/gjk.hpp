#pragma once
/// Internal narrow phase shared by separating_hyperplane.cpp and intersection.cpp: the GJK
/// nearest-point algorithm on support functions of finite point sets with an exact signed-volume
/// sub-distance, a boolean GJK with early exit, and a penetration depth from the facets of the
/// explicit Minkowski difference. Not part of the public API.
///
/// Every routine is a pure function of the two point *sets*: support queries break ties by
/// lexicographic order of the points and the start direction is taken from bounding boxes, so
/// neither the order of the vertices nor duplicates change a single bit of the result.

#include "core/types.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace mrnav::collision::detail {

/// Non-owning view of a finite point set.
struct PointSpan {
  const Vector3* data{nullptr};
  std::size_t size{0};

  [[nodiscard]] const Vector3* begin() const { return data; }
  [[nodiscard]] const Vector3* end() const { return data + size; }
  [[nodiscard]] bool empty() const { return size == 0; }
};

[[nodiscard]] inline PointSpan span(const Points& points) { return {points.data(), points.size()}; }
template <std::size_t N>
[[nodiscard]] PointSpan span(const std::array<Vector3, N>& points) {
  return {points.data(), N};
}

/// True when the set is non-empty and every coordinate is finite.
[[nodiscard]] bool isValid(PointSpan points);

/// Lexicographic (x, then y, then z) three-way comparison of two points: -1, 0 or 1.
[[nodiscard]] int lexCompare(const Vector3& p, const Vector3& q);

/// Order-independent three-way comparison of two point sets (as sets): -1, 0 (equal sets) or 1.
[[nodiscard]] int compareSets(PointSpan a, PointSpan b);

/// Outcome of nearestPoints().
struct NearestPoints {
  /// True when the hulls intersect or their distance is below the rounding level of the data
  /// (1e-13 of the largest of max|a - b|, the extents and the coordinate magnitudes).
  bool intersecting{false};
  /// True when the result passed the optimality (KKT) test within tolerance (or is exact).
  bool converged{false};
  Vector3 closest_a{Vector3::Zero()};  ///< in hull(A); a common point when intersecting
  Vector3 closest_b{Vector3::Zero()};  ///< in hull(B)
  double distance{0.0};                ///< |closest_a - closest_b|
  int iterations{0};
};

/// Closest points of hull(A) and hull(B): the minimum-norm point of hull(A) - hull(B) by GJK with
/// the signed-volume sub-distance. Terminates when the duality gap |v|^2 - min_w v.w is below
/// 1e-12 |v|^2 (or the rounding level of the data); when that KKT test fails on the final iterate
/// the result comes from nearestPointsByHull(). Preconditions: both sets valid (isValid).
[[nodiscard]] NearestPoints nearestPoints(PointSpan a, PointSpan b);

/// The same result from the explicit Minkowski difference: the nearest point of its convex hull's
/// facets. O(|A| |B|) points plus a hull; the fallback of nearestPoints() when its KKT test fails.
[[nodiscard]] NearestPoints nearestPointsByHull(PointSpan a, PointSpan b);

/// True when dist(hull(A), hull(B)) <= tolerance (distances at the rounding level of the data
/// count as 0). Stops as soon as a separating direction certifies the answer.
[[nodiscard]] bool intersects(PointSpan a, PointSpan b, double tolerance);

/// Penetration direction of two intersecting hulls.
struct Penetration {
  /// min over unit n of max_A n.a - min_B n.b: the penetration depth (>= 0 up to rounding) when
  /// the hulls intersect; only meaningful for intersecting hulls (<= 0 otherwise).
  double depth{0.0};
  /// The minimising n (unit), pointing from A towards B.
  Vector3 normal{Vector3::UnitX()};
};

/// Penetration depth and direction from the facets of the convex hull of the explicit Minkowski
/// difference {a - b}. Cost O(|A| |B| log) plus a 3-D hull of |A| |B| points: meant for the rare
/// touching/overlapping cases. Preconditions: both sets valid.
[[nodiscard]] Penetration penetration(PointSpan a, PointSpan b);

/// Triangulated convex hull of a finite point set, facets oriented outwards.
struct ConvexHull {
  int dimension{-1};  ///< affine dimension within tolerance: 0..3 (-1 for no points)
  Points points;      ///< the distinct input points, sorted lexicographically
  std::vector<std::array<int, 3>> faces;  ///< dimension 3: counter-clockwise seen from outside
  std::vector<int> polygon;  ///< dimension 2: hull polygon, counter-clockwise about `normal`
  Vector3 normal{Vector3::UnitZ()};     ///< dimension 2: unit normal of the supporting plane
  Vector3 direction{Vector3::UnitX()};  ///< dimension 1: unit direction of the line
};

/// Incremental 3-D convex hull with a relative tolerance of 1e-12 of the set's extent; points
/// closer than that to a facet plane are treated as on it.
[[nodiscard]] ConvexHull convexHull(PointSpan points);

}  // namespace mrnav::collision::detail
