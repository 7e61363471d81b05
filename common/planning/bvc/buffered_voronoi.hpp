#pragma once
/// Buffered Voronoi cells of sphere-modelled robots and obstacles (Sec. 3.1.2; the BVC of
/// Zhou et al. [135] as extended to obstacles by eBVC, Sec. 4.6.3.1, and used by BVC, Sec. 5.6.1).

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"

#include <optional>
#include <vector>

namespace mrnav::planning::bvc {

/// A ball: the shape model of robots and obstacles in the BVC family (Sec. 4.6.3.3) [m].
struct Sphere {
  Vector3 center{Vector3::Zero()};
  double radius{0.0};
};

/// The smallest sphere containing `box` (centre of the box, half its diagonal; Sec. 4.6.3.3).
[[nodiscard]] Sphere enclosingSphere(const geometry::AlignedBox& box);

/// Distance between the surfaces of two spheres (negative when they overlap) [m].
[[nodiscard]] double surfaceDistance(const Sphere& a, const Sphere& b);

/// Voronoi half-space of `self.center` against `other.center` (Sec. 3.1.2),
/// {x | |x - self| <= |x - other|}, moved towards `self` by (self.radius + other.radius) / 2: the
/// pair's required separation split equally between the two, so two agents that each keep their
/// centre in their own half-space never overlap (for equal radii this is the BVC of [135]).
/// Returns nullopt when the centres coincide (closer than 1e-9 m) and the bisector is undefined.
[[nodiscard]] std::optional<geometry::Hyperplane> bufferedVoronoiHalfSpace(const Sphere& self,
                                                                           const Sphere& other);

/// A buffered Voronoi cell stated on the robot's position p: every face is n.p + a <= 0.
struct BufferedVoronoiCell {
  std::vector<geometry::Hyperplane> faces;  ///< robot faces first, then obstacle faces
  int num_robot_faces{0};
  int num_obstacle_faces{0};

  /// Largest n.p + a over the faces (-infinity when there are none) [m].
  [[nodiscard]] double maxViolation(const Vector3& p) const;
};

/// The cell of a robot at position `position` whose sphere is `shape_at_origin` translated by the
/// position, against `robots` and then `obstacles` (world frame). Returns nullopt when a site
/// coincides with the robot's sphere centre.
[[nodiscard]] std::optional<BufferedVoronoiCell> bufferedVoronoiCell(
    const Vector3& position, const Sphere& shape_at_origin, const std::vector<Sphere>& robots,
    const std::vector<Sphere>& obstacles);

}  // namespace mrnav::planning::bvc
