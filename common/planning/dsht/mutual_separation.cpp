#include "planning/dsht/mutual_separation.hpp"

#include "core/config.hpp"

#include <cmath>
#include <limits>

namespace mrnav::planning::dsht {

namespace {

using collision::SeparationStatus;

constexpr double kCoincidentCentres = 1e-9;
constexpr double kTouchingTolerance = 1e-9;

// Voronoi plane between the enclosing spheres of `a` and `b`, `a` on the negative side: normal
// c_b - c_a, through the point of the centre line that is equally far from both sphere surfaces,
// midpoint + n (r_a - r_b) / 2 (the midpoint form avoids cancellation far from the origin).
MutualSeparation voronoi(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  const Vector3 centre_a = a.center();
  const Vector3 centre_b = b.center();
  const double radius_a = 0.5 * a.size().norm();
  const double radius_b = 0.5 * b.size().norm();
  const Vector3 delta = centre_b - centre_a;
  const double distance = delta.norm();
  MutualSeparation out;
  if (!(distance > kCoincidentCentres)) {
    out.margin = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const Vector3 normal = delta / distance;
  const Vector3 point = 0.5 * (centre_a + centre_b) + (0.5 * (radius_a - radius_b)) * normal;
  out.plane = geometry::Hyperplane::throughPoint(normal, point);
  out.margin = distance - radius_a - radius_b;
  if (out.margin > kTouchingTolerance) {
    out.status = SeparationStatus::kSeparated;
  } else if (out.margin >= -kTouchingTolerance) {
    out.status = SeparationStatus::kTouching;
  } else {
    out.status = SeparationStatus::kOverlapping;
  }
  return out;
}

MutualSeparation svm(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  const collision::Separation separation = collision::svm(a, b, kTouchingTolerance);
  MutualSeparation out;
  out.status = separation.status;
  out.plane = separation.plane;
  out.margin = separation.margin;
  return out;
}

}  // namespace

const char* toString(SeparatorKind kind) {
  switch (kind) {
    case SeparatorKind::kVoronoi:
      return "voronoi";
    case SeparatorKind::kSvm:
      return "svm";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, SeparatorKind& kind) {
  return core::parseEnumByName(text, kind, {SeparatorKind::kVoronoi, SeparatorKind::kSvm});
}

MutualSeparation mutualSeparation(SeparatorKind kind, RobotId self,
                                  const geometry::AlignedBox& self_shape, RobotId other,
                                  const geometry::AlignedBox& other_shape) {
  if (self == other) {
    MutualSeparation invalid;
    invalid.margin = std::numeric_limits<double>::quiet_NaN();
    return invalid;
  }
  const bool self_first = self < other;
  const geometry::AlignedBox& first = self_first ? self_shape : other_shape;
  const geometry::AlignedBox& second = self_first ? other_shape : self_shape;
  MutualSeparation out;
  switch (kind) {
    case SeparatorKind::kVoronoi:
      out = voronoi(first, second);
      break;
    case SeparatorKind::kSvm:
      out = svm(first, second);
      break;
  }
  if (!self_first && out.ok()) {
    out.plane = out.plane.flipped();
  }
  return out;
}

}  // namespace mrnav::planning::dsht
