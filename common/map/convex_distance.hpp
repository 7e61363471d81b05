#pragma once
/// Exact Euclidean distance between an axis-aligned box and a convex polytope (narrowphase of
/// ObstacleMap::boxesNear, Sec. 4.6 obstacle check distance).
///
/// The map's contract over the collision library's exact queries (collision::distance and
/// collision::intersects on the box's 8 corners: GJK with the signed-volume sub-distance, the same
/// kernel as collision::svm): argument checks, the conservative slack of the threshold test and
/// analytic bounds that spare most GJK calls. Distances below the collision library's rounding
/// level (1e-13 of the data's coordinate magnitude and extent) count as 0.

#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"

namespace mrnav::map {

/// Distance [m] between `box` and the convex hull of `shape.vertices()`, 0 when they intersect
/// (closed sets). Throws std::invalid_argument when `shape` has no vertices.
[[nodiscard]] double boxPolytopeDistance(const geometry::AlignedBox& box,
                                         const geometry::ConvexPolytope& shape);

/// Whether boxPolytopeDistance(box, shape) <= threshold [m], stopping as soon as a bound decides
/// it: a vertex's distance, the distance of the shape's bounding box, then the GJK bounds of
/// collision::intersects. Conservative: never false for a distance <= threshold, and true only
/// for distances <= threshold + 1e-9 * max(1, threshold) while all coordinates are within 1 km
/// (in general <= threshold + 5e-10 * max(1, threshold) + 3.5e-13 * the largest coordinate
/// magnitude, the collision library's rounding level). False for a negative threshold; throws
/// std::invalid_argument when `shape` has no vertices or the threshold is NaN.
[[nodiscard]] bool isWithinDistance(const geometry::AlignedBox& box,
                                    const geometry::ConvexPolytope& shape, double threshold);

}  // namespace mrnav::map
