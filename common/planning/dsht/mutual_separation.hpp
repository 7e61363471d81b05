#pragma once
/// Commutative deterministic separating hyperplane computation Omega (Def. 9-10, Sec. 5.3) between
/// the sensed shapes of two robots, in the two forms the dissertation uses: the Voronoi plane of
/// the robots' spheres (BVC / AsyncBVC, Sec. 5.4 and 5.6.2) and the hard-margin SVM between
/// their convex shapes (RLSS Sec. 4.5.3.1, DREAM Sec. 6.3.4.1). See docs/dsht.md "Omega".

#include "collision/separating_hyperplane.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"

#include <string>

namespace mrnav::planning::dsht {

/// Which Omega the team shares (Sec. 5.5.1: given to every robot before navigation).
enum class SeparatorKind {
  /// Voronoi plane of the shapes' enclosing spheres: normal along the centre line, placed so that
  /// both spheres are equally far from it (the bisector of the centres for equal radii, the
  /// Voronoi hyperplane of Sec. 5.4 / 5.6.2); robots buffer it by their own radius when planning.
  kVoronoi,
  /// Hard-margin SVM between the two boxes (Sec. 3.1.1; collision::svm).
  kSvm,
};
[[nodiscard]] const char* toString(SeparatorKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, SeparatorKind& kind);

/// Omega's plane for one ordered pair, `self` on the negative side {x | n.x + a <= 0}.
struct MutualSeparation {
  /// kSeparated / kTouching: the plane separates the shapes; kOverlapping: the shapes intersect
  /// and the plane is finite but does not separate them; kInvalidInput: equal robot ids or
  /// coincident sphere centres (kVoronoi), `plane` is the default plane.
  collision::SeparationStatus status{collision::SeparationStatus::kInvalidInput};
  geometry::Hyperplane plane{};
  /// Signed gap between the two shapes as Omega measures it (sphere surfaces for kVoronoi, the
  /// boxes for kSvm) [m]; negative when they overlap, NaN for kInvalidInput.
  double margin{0.0};
  [[nodiscard]] bool ok() const { return status != collision::SeparationStatus::kInvalidInput; }
};

/// Omega(R_self, R_other) of Def. 9 with the pair put in a canonical order by robot id: the robot
/// with the smaller id is argument A, and the robot with the larger id receives the exact
/// negation (Hyperplane::flipped) of A's plane. Hence
///   mutualSeparation(k, a, A, b, B).plane == mutualSeparation(k, b, B, a, A).plane.flipped()
/// bit for bit (compared with ==) on every call, for every pair of shapes, including equal ones.
/// Both robots must run the same build (the same floating-point code) for the equality to hold
/// across machines. Shapes are world-frame occupied regions [m]. Never throws.
[[nodiscard]] MutualSeparation mutualSeparation(SeparatorKind kind, RobotId self,
                                                const geometry::AlignedBox& self_shape,
                                                RobotId other,
                                                const geometry::AlignedBox& other_shape);

}  // namespace mrnav::planning::dsht
