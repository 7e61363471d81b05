#pragma once
/// Exact Euclidean distance between an axis-aligned box and a convex polytope (narrowphase of
/// ObstacleMap::boxesNear, Sec. 4.6 obstacle check distance).
///
/// Gilbert-Johnson-Keerthi iteration on the Minkowski difference box - hull(vertices), with a
/// closest-point-on-simplex step by Voronoi-region tests. Every iterate is a point of the
/// difference, so its norm is an upper bound on the distance, and each support point gives a
/// lower bound; iteration stops when they agree to a relative 1e-10 (or 1e-12 m absolute).

#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"

namespace mrnav::map {

/// Distance [m] between `box` and the convex hull of `shape.vertices()`, 0 when they intersect
/// (closed sets). Throws std::invalid_argument when `shape` has no vertices.
[[nodiscard]] double boxPolytopeDistance(const geometry::AlignedBox& box,
                                         const geometry::ConvexPolytope& shape);

/// Whether boxPolytopeDistance(box, shape) <= threshold [m], stopping as soon as the GJK bounds
/// decide it. Conservative: never false for a distance <= threshold, and true only for distances
/// <= threshold + 1e-9 * max(1, threshold). False for a negative threshold; throws
/// std::invalid_argument when `shape` has no vertices or the threshold is NaN.
[[nodiscard]] bool isWithinDistance(const geometry::AlignedBox& box,
                                    const geometry::ConvexPolytope& shape, double threshold);

}  // namespace mrnav::map
