#pragma once
/// Hard-margin SVM hyperplanes between convex sets (Sec. 3.1.1) computed as the perpendicular
/// bisector of the closest points of the two convex hulls, and the snap / shift operations that
/// turn them into trajectory constraints (Sec. 4.5.3.1, Sec. 6.3.4.1, Fig. 6.4).
///
/// The hard-margin SVM  min |n|^2  s.t.  n.x + a <= -1 (x in A),  n.x + a >= 1 (x in B)  has the
/// nearest-point problem between hull(A) and hull(B) as its dual, so its unit-normal plane is
///   n = (c_B - c_A) / |c_B - c_A|,  a = -n.(c_A + c_B) / 2,
/// with (c_A, c_B) the closest points; the QP's margin 2/|n_qp| equals |c_B - c_A|. The closest
/// points are the minimum-norm point of hull(A) - hull(B), found exactly by GJK.
///
/// Mutual computability (Def. 9-10): svm() orders its two arguments canonically before
/// computing and flips the result for the other order, and the computation is a pure function
/// of the two point sets (vertex order and duplicates do not matter), so svm(b, a) returns
/// exactly (bit for bit) the flipped plane of svm(a, b), on every call and thread. The one
/// exception is a == b as sets (no plane equals its own flip): both orders return the same plane.
///
/// Buffered constraints. With robot region R (a shape or a sweep of it), obstacle or teammate
/// region Q and robot shape R0 at the origin:
///   RLSS, Sec. 4.5.3.1:  h = shiftByShape(svm(R, Q).plane, R0)
///   DREAM, Sec. 6.3.4.1: h = shiftByShape(snapToPoints(svm(R, Q).plane, Q), R0)
/// and the trajectory (Bezier control points p) is constrained by h.normal().p + h.offset() <= 0.
/// shiftByShape sets a' = a + max_{y in R0} n.y (geometry::bufferBy), so p in h implies
/// R0 + p lies in the SVM's (or the snapped plane's) negative half-space. Snapping moves the
/// plane to touch Q, which enlarges the robot's side; use it only against sets that do not
/// compute the same plane themselves (static obstacles, predicted dynamic obstacles): robot-robot
/// planes must stay the unsnapped SVM so that both robots' half-spaces are disjoint.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"
#include "geometry/hyperplane.hpp"

namespace mrnav::collision {

/// Outcome of a separating-hyperplane computation.
enum class SeparationStatus {
  kSeparated,     ///< hulls apart by more than the touching tolerance; plane is the SVM
  kTouching,      ///< |signed distance| <= tolerance; plane weakly separates (contact plane)
  kOverlapping,   ///< hulls penetrate by more than the tolerance; plane is finite, not separating
  kInvalidInput,  ///< an empty set or a non-finite coordinate
};
[[nodiscard]] const char* toString(SeparationStatus status);

/// Separating hyperplane between sets A and B: A on the negative side {x | n.x + a <= 0}, B on
/// the positive side.
struct Separation {
  SeparationStatus status{SeparationStatus::kInvalidInput};
  /// kSeparated: the hard-margin SVM (bisector of closest_a, closest_b). kTouching: the SVM when
  /// the hulls are apart, otherwise the contact plane (minimum-penetration direction) through the
  /// contact. kOverlapping: the plane normal to the minimum-penetration direction, centred in
  /// the overlap. kInvalidInput: the default plane.
  geometry::Hyperplane plane{};
  /// Signed distance between the hulls [m]: their Euclidean distance when apart, minus the
  /// penetration depth when they overlap; NaN for kInvalidInput.
  double margin{0.0};
  /// Closest point of hull(A) [m]; for intersecting hulls a point common to both.
  Vector3 closest_a{Vector3::Zero()};
  /// Closest point of hull(B) [m]; equals closest_a for intersecting hulls.
  Vector3 closest_b{Vector3::Zero()};
  /// GJK iterations spent.
  int iterations{0};
};

/// Hard-margin SVM between hull(a) and hull(b) (Sec. 3.1.1), exact to rounding; touching when the
/// signed distance is within `touching_tolerance` [m] of 0 (a negative or NaN tolerance counts as
/// 0). Never throws; svm(b, a) is exactly the flipped result of svm(a, b) (Def. 9). Cost: about
/// 0.4 us for 8 vs 16 points when apart; overlap and exact contact build a hull of the |a| |b|
/// Minkowski-difference points (about 10 us).
[[nodiscard]] Separation svm(const Points& a, const Points& b, double touching_tolerance = 1e-9);
/// svm() on the vertices of two polytopes (vertex form, Def. 5).
[[nodiscard]] Separation svm(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b,
                             double touching_tolerance = 1e-9);
/// svm() on the corners of two boxes; equal bit for bit to svm() on their ConvexPolytope forms.
[[nodiscard]] Separation svm(const geometry::AlignedBox& a, const geometry::AlignedBox& b,
                             double touching_tolerance = 1e-9);
/// svm() between a box and a polytope (e.g. a robot box and a swept box).
[[nodiscard]] Separation svm(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b,
                             double touching_tolerance = 1e-9);
/// svm() between a polytope and a box (e.g. a swept robot box and an obstacle cell).
[[nodiscard]] Separation svm(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b,
                             double touching_tolerance = 1e-9);

/// "Snap" of Fig. 6.4 / Sec. 6.3.4.1: the plane moved along its normal (normal unchanged) until it
/// touches the obstacle points from the negative side, i.e. offset = -min_{q} n.q; maximises the
/// negative half-space among planes with this normal that exclude the obstacle's interior.
/// Throws std::invalid_argument for an empty set.
[[nodiscard]] geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane,
                                                const Points& obstacle);
/// snapToPoints() on the vertices of a polytope.
[[nodiscard]] geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane,
                                                const geometry::ConvexPolytope& obstacle);
/// snapToPoints() on a box.
[[nodiscard]] geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane,
                                                const geometry::AlignedBox& obstacle);

/// "Shift" by the robot shape (Sec. 4.5.3.1: H_a' = H_a + max_{y in R0} n.y): positions p in the
/// result place R0 + p in the input half-space. Same as geometry::bufferBy.
[[nodiscard]] inline geometry::Hyperplane shiftByShape(
    const geometry::Hyperplane& plane, const geometry::ConvexPolytope& shape_at_origin) {
  return geometry::bufferBy(plane, shape_at_origin);
}
/// shiftByShape() for a box robot shape placed at the origin.
[[nodiscard]] inline geometry::Hyperplane shiftByShape(
    const geometry::Hyperplane& plane, const geometry::AlignedBox& shape_at_origin) {
  return geometry::bufferBy(plane, shape_at_origin);
}

}  // namespace mrnav::collision
