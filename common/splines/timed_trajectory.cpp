#include "splines/timed_trajectory.hpp"

#include <algorithm>

namespace mrnav::splines {

Vector3 playback(const TimedTrajectory& timed, double t, int k) {
  const double local = t - timed.activation_s;
  if (k > 0 && (local < 0.0 || local >= timed.trajectory.duration())) {
    return Vector3::Zero();
  }
  return timed.trajectory.derivative(std::clamp(local, 0.0, timed.trajectory.duration()), k);
}

}  // namespace mrnav::splines
