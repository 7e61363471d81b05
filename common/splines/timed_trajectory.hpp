#pragma once
/// Trajectory playback shared by the world dynamics (which execute trajectories) and the planners
/// (which predict what the world executes): a trajectory starts at its activation time and holds
/// its end position at rest afterwards (App. C.5.2).

#include "core/types.hpp"
#include "splines/piecewise_bezier.hpp"

#include <cstdint>

namespace mrnav::splines {

/// A trajectory with the instant its local time 0 maps to.
struct TimedTrajectory {
  double activation_s{0.0};    ///< [s], clock of the run
  std::uint64_t plan_id{0};    ///< planner iteration that produced it
  PiecewiseBezier trajectory;  ///< non-empty
  double speed_bound{0.0};     ///< control-point bound of |velocity| [m/s]
};

/// Derivative k >= 0 of the played-back position at time t [m/s^k]: before the activation the
/// start, after the end the end position at rest.
[[nodiscard]] Vector3 playback(const TimedTrajectory& timed, double t, int k);

}  // namespace mrnav::splines
