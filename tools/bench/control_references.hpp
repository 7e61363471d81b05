#pragma once
/// Reference trajectories shared by the controller benchmarks (bench_control.cpp on the
/// reference model, bench_world.cpp on the Bullet world).

#include "control/lee_controller.hpp"

#include <cmath>

namespace mrnav::bench {

/// Lemniscate of Gerono x = R sin(wt), y = (R/2) sin(2wt) at z = 2 m, R = 3 m, peak speed
/// sqrt(2) R w = `speed` [m/s].
inline control::ReferenceSample figureEight(double t, double speed) {
  const double r = 3.0;
  const double w = speed / (std::sqrt(2.0) * r);
  control::ReferenceSample s;
  s.position = Vector3(r * std::sin(w * t), 0.5 * r * std::sin(2 * w * t), 2.0);
  s.velocity = Vector3(r * w * std::cos(w * t), r * w * std::cos(2 * w * t), 0.0);
  s.acceleration = Vector3(-r * w * w * std::sin(w * t), -2 * r * w * w * std::sin(2 * w * t), 0.0);
  return s;
}

/// Lap time of figureEight at peak speed `speed` [s].
inline double figureEightLap(double speed) { return 2.0 * 3.14159265358979323846 * std::sqrt(2.0) * 3.0 / speed; }

}  // namespace mrnav::bench
