#pragma once

#include <utility>
#include <vector>

#include "splines/timed_trajectory.hpp"

namespace mrnav::sim::testing {

/// A straight constant-speed trajectory from `a` to `b` taking `duration` seconds, activated at
/// `activation`.
inline splines::TimedTrajectory straight(const Vector3& a, const Vector3& b, double duration, double activation,
                                         std::uint64_t plan_id = 0) {
  splines::TimedTrajectory t;
  t.activation_s = activation;
  t.plan_id = plan_id;
  t.trajectory = splines::PiecewiseBezier({splines::Bezier(Points{a, b}, duration)});
  t.speed_bound = t.trajectory.maxDerivativeNormBound(1);
  return t;
}

}  // namespace mrnav::sim::testing
