#include "collision/separating_hyperplane.hpp"

#include "collision/detail/gjk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mrnav::collision {
namespace {

using detail::PointSpan;

// Plane data before normalisation by the Hyperplane constructor, so that the flipped plane can
// be built from the negated raw values (exact negation of the stored plane).
struct RawSeparation {
  SeparationStatus status{SeparationStatus::kInvalidInput};
  Vector3 normal{Vector3::UnitX()};
  double offset{0.0};
  double margin{std::numeric_limits<double>::quiet_NaN()};
  Vector3 closest_a{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vector3 closest_b{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
  int iterations{0};
};

// max_A n.a and min_B n.b.
double maxDot(PointSpan s, const Vector3& n) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vector3& p : s) {
    best = std::max(best, n.dot(p));
  }
  return best;
}

double minDot(PointSpan s, const Vector3& n) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3& p : s) {
    best = std::min(best, n.dot(p));
  }
  return best;
}

// The SVM for arguments already in canonical order.
RawSeparation solveCanonical(PointSpan a, PointSpan b, double touching_tolerance) {
  RawSeparation out;
  const detail::NearestPoints nearest = detail::nearestPoints(a, b);
  out.iterations = nearest.iterations;
  out.closest_a = nearest.closest_a;
  out.closest_b = nearest.closest_b;
  if (!nearest.intersecting) {
    const Vector3 gap = nearest.closest_b - nearest.closest_a;
    out.margin = gap.norm();
    out.normal = gap / out.margin;
    out.offset = -0.5 * out.normal.dot(nearest.closest_a + nearest.closest_b);
    out.status = out.margin <= touching_tolerance ? SeparationStatus::kTouching
                                                  : SeparationStatus::kSeparated;
    return out;
  }
  // Distance zero to rounding: the direction comes from the penetration, not from v.
  const detail::Penetration pen = detail::penetration(a, b);
  out.normal = pen.normal;
  out.offset = -0.5 * (maxDot(a, pen.normal) + minDot(b, pen.normal));
  out.margin = -pen.depth;
  out.status = out.margin >= -touching_tolerance ? SeparationStatus::kTouching
                                                 : SeparationStatus::kOverlapping;
  return out;
}

Separation toSeparation(const RawSeparation& raw, bool flip) {
  Separation out;
  out.status = raw.status;
  out.margin = raw.margin;
  out.iterations = raw.iterations;
  if (flip) {
    out.plane = geometry::Hyperplane(-raw.normal, -raw.offset);
    out.closest_a = raw.closest_b;
    out.closest_b = raw.closest_a;
  } else {
    out.plane = geometry::Hyperplane(raw.normal, raw.offset);
    out.closest_a = raw.closest_a;
    out.closest_b = raw.closest_b;
  }
  return out;
}

Separation svmSpans(PointSpan a, PointSpan b, double touching_tolerance) {
  if (!detail::isValid(a) || !detail::isValid(b)) {
    Separation out;
    out.status = SeparationStatus::kInvalidInput;
    out.margin = std::numeric_limits<double>::quiet_NaN();
    out.closest_a = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
    out.closest_b = out.closest_a;
    return out;
  }
  if (!(touching_tolerance >= 0.0)) {
    touching_tolerance = 0.0;
  }
  // Canonical order: the lexicographically smaller set goes first (Def. 9).
  const bool flip = detail::compareSets(a, b) > 0;
  const RawSeparation raw =
      flip ? solveCanonical(b, a, touching_tolerance) : solveCanonical(a, b, touching_tolerance);
  return toSeparation(raw, flip);
}

double minAlongPoints(PointSpan s, const Vector3& n) {
  if (s.empty()) {
    throw std::invalid_argument("snapToPoints: empty obstacle point set");
  }
  return minDot(s, n);
}

geometry::Hyperplane snapSpan(const geometry::Hyperplane& plane, PointSpan obstacle) {
  // The obstacle point lowest along the normal ends up on the plane.
  return geometry::Hyperplane(plane.normal(), -minAlongPoints(obstacle, plane.normal()));
}

}  // namespace

const char* toString(SeparationStatus status) {
  switch (status) {
    case SeparationStatus::kSeparated:
      return "separated";
    case SeparationStatus::kTouching:
      return "touching";
    case SeparationStatus::kOverlapping:
      return "overlapping";
    case SeparationStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

Separation svm(const Points& a, const Points& b, double touching_tolerance) {
  return svmSpans(detail::span(a), detail::span(b), touching_tolerance);
}

Separation svm(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b,
               double touching_tolerance) {
  return svmSpans(detail::span(a.vertices()), detail::span(b.vertices()), touching_tolerance);
}

Separation svm(const geometry::AlignedBox& a, const geometry::AlignedBox& b,
               double touching_tolerance) {
  const auto va = a.vertices();
  const auto vb = b.vertices();
  return svmSpans(detail::span(va), detail::span(vb), touching_tolerance);
}

Separation svm(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b,
               double touching_tolerance) {
  const auto va = a.vertices();
  return svmSpans(detail::span(va), detail::span(b.vertices()), touching_tolerance);
}

Separation svm(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b,
               double touching_tolerance) {
  const auto vb = b.vertices();
  return svmSpans(detail::span(a.vertices()), detail::span(vb), touching_tolerance);
}

geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane, const Points& obstacle) {
  return snapSpan(plane, detail::span(obstacle));
}

geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane,
                                  const geometry::ConvexPolytope& obstacle) {
  return snapSpan(plane, detail::span(obstacle.vertices()));
}

geometry::Hyperplane snapToPoints(const geometry::Hyperplane& plane,
                                  const geometry::AlignedBox& obstacle) {
  const auto corners = obstacle.vertices();
  return snapSpan(plane, detail::span(corners));
}

}  // namespace mrnav::collision
