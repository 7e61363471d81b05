#pragma once
/// Exact intersection and distance queries between boxes and convex polytopes (swept boxes,
/// App. A Lemma 5) for validity checks and collision accounting. Box-box queries are analytic;
/// queries involving a polytope run GJK with an exact sub-distance on the vertex support functions
/// (the same kernel as svm()). FclShape offers the same queries through FCL 0.7 as an independent
/// implementation; FCL types stay out of this header.
///
/// All sets are closed: touching sets intersect. Distances at the rounding level of the data
/// (below 1e-13 of the largest extent or coordinate magnitude) count as 0.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"

#include <memory>

namespace mrnav::collision {

/// Distance between two convex sets with witness points.
struct DistanceResult {
  /// Euclidean distance [m]; 0 when the sets intersect.
  double distance{0.0};
  /// True when the sets intersect (distance 0).
  bool intersecting{false};
  /// Nearest point of the first set [m]; a common point when intersecting.
  Vector3 closest_a{Vector3::Zero()};
  /// Nearest point of the second set [m]; equals closest_a when intersecting.
  Vector3 closest_b{Vector3::Zero()};
};

/// True when the segment a -> b meets the box [lo, hi] (closed sets; slab method).
[[nodiscard]] bool segmentIntersectsBox(const Vector3& a, const Vector3& b, const Vector3& lo,
                                        const Vector3& hi);

/// True when dist(a, b) <= tolerance [m] (closed sets: touching boxes intersect).
[[nodiscard]] bool intersects(const geometry::AlignedBox& a, const geometry::AlignedBox& b,
                              double tolerance = 0.0);
/// True when dist(a, hull(b)) <= tolerance [m]; b must be non-empty (ConvexPolytope invariant).
[[nodiscard]] bool intersects(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b,
                              double tolerance = 0.0);
/// True when dist(hull(a), b) <= tolerance [m].
[[nodiscard]] bool intersects(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b,
                              double tolerance = 0.0);
/// True when dist(hull(a), hull(b)) <= tolerance [m].
[[nodiscard]] bool intersects(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b,
                              double tolerance = 0.0);

/// Distance and closest points of two boxes (analytic).
[[nodiscard]] DistanceResult distance(const geometry::AlignedBox& a, const geometry::AlignedBox& b);
/// Distance and closest points of a box and a polytope (GJK).
[[nodiscard]] DistanceResult distance(const geometry::AlignedBox& a,
                                      const geometry::ConvexPolytope& b);
/// Distance and closest points of a polytope and a box (GJK).
[[nodiscard]] DistanceResult distance(const geometry::ConvexPolytope& a,
                                      const geometry::AlignedBox& b);
/// Distance and closest points of two polytopes (GJK).
[[nodiscard]] DistanceResult distance(const geometry::ConvexPolytope& a,
                                      const geometry::ConvexPolytope& b);

/// Signed distance [m]: the distance when apart, minus the penetration depth (the shortest
/// translation that separates the sets) when they overlap. Analytic for boxes.
[[nodiscard]] double signedDistance(const geometry::AlignedBox& a, const geometry::AlignedBox& b);
/// Signed distance of a box and a polytope [m]; the penetration case costs a hull of the
/// |a| x |b| Minkowski-difference points (about 10 us for 8 x 16).
[[nodiscard]] double signedDistance(const geometry::AlignedBox& a,
                                    const geometry::ConvexPolytope& b);
/// Signed distance of a polytope and a box [m].
[[nodiscard]] double signedDistance(const geometry::ConvexPolytope& a,
                                    const geometry::AlignedBox& b);
/// Signed distance of two polytopes [m].
[[nodiscard]] double signedDistance(const geometry::ConvexPolytope& a,
                                    const geometry::ConvexPolytope& b);

/// A box or convex polytope converted once into FCL geometry (fcl::Box / fcl::Convex with its
/// triangulated hull, double precision) for repeated FCL queries. Immutable; copies share it.
class FclShape {
 public:
  /// fcl::Box of the box's size placed at its centre.
  explicit FclShape(const geometry::AlignedBox& box);
  /// fcl::Convex of the polytope's hull; flat polytopes get their polygon as two faces.
  explicit FclShape(const geometry::ConvexPolytope& polytope);
  ~FclShape();
  FclShape(const FclShape&);
  FclShape& operator=(const FclShape&);
  FclShape(FclShape&&) noexcept;
  FclShape& operator=(FclShape&&) noexcept;

  struct Impl;
  /// Backend handle, used by the fcl* queries.
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// fcl::collide on the two shapes (FCL's own tolerance; touching is not reliably reported).
[[nodiscard]] bool fclIntersects(const FclShape& a, const FclShape& b);
/// fcl::distance with nearest points (tolerance 1e-10 m), the smaller result of FCL's libccd and
/// independent GJK solvers (each stops early on some pairs); distance 0 when colliding.
[[nodiscard]] DistanceResult fclDistance(const FclShape& a, const FclShape& b);
/// Signed distance through FCL: fclDistance() when apart, otherwise minus the penetration depth
/// of fcl::distance with enable_signed_distance (libccd EPA); NaN when FCL's EPA fails.
[[nodiscard]] double fclSignedDistance(const FclShape& a, const FclShape& b);

}  // namespace mrnav::collision
