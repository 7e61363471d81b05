#include "planning/bvc/buffered_voronoi.hpp"

#include <algorithm>
#include <limits>

namespace mrnav::planning::bvc {

namespace {
constexpr double kCoincidentSites = 1e-9;
}  // namespace

Sphere enclosingSphere(const geometry::AlignedBox& box) {
  return Sphere{box.center(), 0.5 * box.size().norm()};
}

double surfaceDistance(const Sphere& a, const Sphere& b) {
  return (a.center - b.center).norm() - a.radius - b.radius;
}

std::optional<geometry::Hyperplane> bufferedVoronoiHalfSpace(const Sphere& self,
                                                             const Sphere& other) {
  const Vector3 delta = other.center - self.center;
  const double distance = delta.norm();
  if (!(distance > kCoincidentSites)) {
    return std::nullopt;
  }
  // Sec. 3.1.2: normal other - self through the midpoint; the midpoint form avoids the
  // cancellation of (|self|^2 - |other|^2) / 2 far from the origin.
  const Vector3 normal = delta / distance;
  const Vector3 midpoint = 0.5 * (self.center + other.center);
  return geometry::Hyperplane::throughPoint(normal, midpoint)
      .shifted(-0.5 * (self.radius + other.radius));
}

double BufferedVoronoiCell::maxViolation(const Vector3& p) const {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& face : faces) {
    worst = std::max(worst, face.signedDistance(p));
  }
  return worst;
}

std::optional<BufferedVoronoiCell> bufferedVoronoiCell(const Vector3& position,
                                                       const Sphere& shape_at_origin,
                                                       const std::vector<Sphere>& robots,
                                                       const std::vector<Sphere>& obstacles) {
  const Sphere self{position + shape_at_origin.center, shape_at_origin.radius};
  BufferedVoronoiCell cell;
  cell.faces.reserve(robots.size() + obstacles.size());
  const auto add = [&](const Sphere& other) {
    const auto face = bufferedVoronoiHalfSpace(self, other);
    if (!face) {
      return false;
    }
    // The face holds the sphere centre p + c0; restated on p: n.p + (a + n.c0) <= 0.
    cell.faces.emplace_back(face->normal(),
                            face->offset() + face->normal().dot(shape_at_origin.center));
    return true;
  };
  for (const auto& other : robots) {
    if (!add(other)) {
      return std::nullopt;
    }
  }
  for (const auto& other : obstacles) {
    if (!add(other)) {
      return std::nullopt;
    }
  }
  cell.num_robot_faces = static_cast<int>(robots.size());
  cell.num_obstacle_faces = static_cast<int>(obstacles.size());
  return cell;
}

}  // namespace mrnav::planning::bvc
