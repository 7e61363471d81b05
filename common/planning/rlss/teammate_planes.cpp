#include "planning/rlss/teammate_planes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrnav::planning::rlss {
namespace {

/// Shapes closer than this along a candidate normal do not make it a candidate [m].
constexpr double kMinGap = 1e-3;

struct Candidate {
  collision::Separation sep;
  double excess{std::numeric_limits<double>::infinity()};
};

/// Plane with unit normal n (first towards second) in the middle of the gap, and the braking
/// excess max_r(u_r^2 / (2 a)) - g it asks (g = half the gap); false when the gap is < kMinGap.
bool evaluate(const TeammatePair& pair, const Vector3& n, double deceleration, Candidate& out) {
  const double first_top = pair.first.support(n);
  const double second_bottom = -pair.second.support(-n);
  const double gap = second_bottom - first_top;
  if (!(gap >= kMinGap)) {
    return false;
  }
  out.sep.status = collision::SeparationStatus::kSeparated;
  out.sep.plane = geometry::Hyperplane(n, -0.5 * (first_top + second_bottom));
  out.sep.margin = gap;
  const double u_first = std::max(0.0, n.dot(pair.first_velocity));
  const double u_second = std::max(0.0, -n.dot(pair.second_velocity));
  const double u = std::max(u_first, u_second);
  out.excess = u * u / (2.0 * deceleration) - 0.5 * gap;
  return true;
}

}  // namespace

collision::Separation teammatePlane(const TeammatePair& pair, double deceleration) {
  const collision::Separation svm = collision::svm(pair.first, pair.second);
  if (svm.status != collision::SeparationStatus::kSeparated || !(deceleration > 0.0) ||
      !pair.first_velocity.allFinite() || !pair.second_velocity.allFinite()) {
    return svm;
  }
  const Vector3 n_svm = svm.plane.normal();
  Candidate best;
  Candidate c;
  const auto consider = [&](const Vector3& n) {
    if (!evaluate(pair, n, deceleration, c)) {
      return false;
    }
    if (c.excess <= 0.0) {
      return true;
    }
    if (c.excess < best.excess) {
      best = c;
    }
    return false;
  };
  // The SVM itself, as in the text, whenever both robots can brake for it.
  if (consider(n_svm)) {
    return svm;
  }
  if (pair.last_normal.allFinite()) {
    for (const double step : kTeammateTurnSteps) {
      const Vector3 blend = step * n_svm + (1.0 - step) * pair.last_normal;
      if (blend.norm() > 1e-6 && consider(blend.normalized())) {
        return c.sep;
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      if (consider(sign * Vector3::Unit(axis))) {
        return c.sep;
      }
    }
  }
  return std::isfinite(best.excess) ? best.sep : svm;
}

}  // namespace mrnav::planning::rlss
