#pragma once
/// Exact, conservative collision tests between box sweeps for DREAM's search (Sec. 6.3.3): the
/// time domain is ignored ("sweep-versus-sweep"), so a reported miss is a miss at every time.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"

namespace mrnav::planning::dream {

/// True when box `a` (given at the origin) swept along a0 -> a1 meets box `b` (at the origin)
/// swept along b0 -> b1, as closed sets (touching counts as meeting; `tolerance` [m] >= 0 widens
/// the test). Both sweeps are zonotopes, so their Minkowski difference is the zonotope with
/// generators e_x, e_y, e_z, a1 - a0 and b1 - b0, and the separating axis test over the cross
/// products of generator pairs (3 + 6 + 1 axes) is exact. A static obstacle is the case
/// b0 = b1 = 0 with `b` in world coordinates.
[[nodiscard]] bool sweepsIntersect(const geometry::AlignedBox& a, const Vector3& a0,
                                   const Vector3& a1, const geometry::AlignedBox& b,
                                   const Vector3& b0, const Vector3& b1, double tolerance = 0.0);

/// Smallest box containing box `shape` (at the origin) swept along p0 -> p1.
[[nodiscard]] geometry::AlignedBox sweepBounds(const geometry::AlignedBox& shape, const Vector3& p0,
                                               const Vector3& p1);

/// Distance from point x to the segment a -> b [m].
[[nodiscard]] double pointSegmentDistance(const Vector3& x, const Vector3& a, const Vector3& b);

/// Distance between the segments a0 -> a1 and b0 -> b1 [m].
[[nodiscard]] double segmentSegmentDistance(const Vector3& a0, const Vector3& a1, const Vector3& b0,
                                            const Vector3& b1);

}  // namespace mrnav::planning::dream
