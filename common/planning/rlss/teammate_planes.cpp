#include "planning/rlss/teammate_planes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrnav::planning::rlss {
namespace {

/// Shapes closer than this along a candidate normal do not make it a candidate [m].
constexpr double kMinGap = 1e-3;
/// Least share of the gap either robot of the pair keeps on its side of the plane.
constexpr double kMinShare = 0.1;

struct Candidate {
  collision::Separation sep;
  double excess{std::numeric_limits<double>::infinity()};
  bool middle_ok{false};  ///< both robots can also brake for the plane in the gap's middle
};

/// Plane with unit normal n (first towards second) across the gap between the shapes, and the
/// braking excess it asks, max_r(u_r^2 / (2 a) - g_r), g_r being robot r's distance to it; false
/// when the gap is < kMinGap. The plane splits the gap so that both robots keep the same room
/// beyond their braking distances d_r = u_r^2 / (2 a): g_first = (gap + d_first - d_second) / 2,
/// each robot keeping at least kMinShare of the gap (the middle when neither approaches).
bool evaluate(const TeammatePair& pair, const Vector3& n, double deceleration, Candidate& out) {
  const double first_top = pair.first.support(n);
  const double second_bottom = -pair.second.support(-n);
  const double gap = second_bottom - first_top;
  if (!(gap >= kMinGap)) {
    return false;
  }
  const double u_first = std::max(0.0, n.dot(pair.first_velocity));
  const double u_second = std::max(0.0, -n.dot(pair.second_velocity));
  const double d_first = u_first * u_first / (2.0 * deceleration);
  const double d_second = u_second * u_second / (2.0 * deceleration);
  const double g_first =
      std::clamp(0.5 * (gap + d_first - d_second), kMinShare * gap, (1.0 - kMinShare) * gap);
  out.sep.status = collision::SeparationStatus::kSeparated;
  out.sep.plane = geometry::Hyperplane(n, -(first_top + g_first));
  out.sep.margin = gap;
  out.excess = std::max(d_first - g_first, d_second - (gap - g_first));
  out.middle_ok = std::max(d_first, d_second) <= 0.5 * gap;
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
  // The SVM itself, as in the text, whenever both robots can brake for it; its normal with the
  // gap split by the braking distances when only that lets both brake.
  if (consider(n_svm)) {
    return c.middle_ok ? svm : c.sep;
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
