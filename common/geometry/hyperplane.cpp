#include "geometry/hyperplane.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mrnav::geometry {
namespace {

constexpr double kMinNormalNorm = 1e-12;

}  // namespace

Hyperplane::Hyperplane(const Vector3& normal, double offset) {
  if (!normal.allFinite() || !std::isfinite(offset)) {
    throw std::invalid_argument("Hyperplane: normal and offset must be finite");
  }
  const double norm = normal.norm();
  if (!(norm > kMinNormalNorm)) {
    throw std::invalid_argument("Hyperplane: normal must be non-zero, got norm " +
                                std::to_string(norm));
  }
  normal_ = normal / norm;
  offset_ = offset / norm;
}

Hyperplane Hyperplane::throughPoint(const Vector3& normal, const Vector3& point) {
  if (!point.allFinite()) {
    throw std::invalid_argument("Hyperplane::throughPoint: point must be finite");
  }
  Hyperplane plane(normal, 0.0);
  plane.offset_ = -plane.normal_.dot(point);
  return plane;
}

Hyperplane Hyperplane::flipped() const {
  Hyperplane plane;
  plane.normal_ = -normal_;
  plane.offset_ = -offset_;
  return plane;
}

Hyperplane Hyperplane::shifted(double distance) const {
  if (!std::isfinite(distance)) {
    throw std::invalid_argument("Hyperplane::shifted: distance must be finite");
  }
  Hyperplane plane = *this;
  plane.offset_ = offset_ - distance;
  return plane;
}

bool HalfSpacePolytope::contains(const Vector3& p, double tolerance) const {
  for (const Hyperplane& face : faces) {
    if (!face.inHalfSpace(p, tolerance)) {
      return false;
    }
  }
  return true;
}

}  // namespace mrnav::geometry
