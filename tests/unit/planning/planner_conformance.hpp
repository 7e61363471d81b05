#pragma once
/// Helpers of the planner conformance suite (planner_conformance_test.cpp, conventions "Tests",
/// after OMPL's PlannerTest), which runs over every planner of the registry, and of the
/// planner-specific tests. Scenarios are small 3D worlds with box robots (0.2 m cubes), leaf boxes
/// of a 0.5 m ObstacleMap and straight desired trajectories at the velocity limit.

#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"
#include "splines/piecewise_bezier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

namespace mrnav::planning::testing {

/// Time over which a plan must avoid the other robots' current shapes: one replanning period of
/// the dissertation's experiments (Sec. 4.6), the part executed before the next plan.
inline constexpr double kRobotSafeHorizon = 0.1;
/// Sampling step of the collision and limit checks [s].
inline constexpr double kCheckStep = 0.002;

/// Straight desired trajectory from `from` to `to` travelled at `speed`.
inline splines::PiecewiseBezier straightLine(const Vector3& from, const Vector3& to, double speed) {
  const double duration = std::max((to - from).norm() / speed, 1e-3);
  return splines::PiecewiseBezier({splines::Bezier(Points{from, to}, duration)});
}

/// Task of a 0.2 m cube robot in the Sec. 4.6 workspace with the Sec. 4.6 limits.
inline RobotTask makeTask(const Vector3& from, const Vector3& to, int continuity = 2,
                          std::uint32_t id = 0) {
  RobotTask task;
  task.id = RobotId{id};
  task.continuity = continuity;
  task.max_derivative = {3.67, 4.88};
  task.desired = straightLine(from, to, task.max_derivative.front());
  return task;
}

/// Snapshot of a robot at rest at `position`.
inline Snapshot atRest(const Vector3& position, int continuity, double time = 0.0) {
  Snapshot s;
  s.time = time;
  s.state.assign(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
  s.state[0] = position;
  return s;
}

/// The state of `trajectory` at local time t, derivatives 0..continuity.
inline std::vector<Vector3> stateAt(const splines::PiecewiseBezier& trajectory, double t,
                                    int continuity) {
  std::vector<Vector3> state;
  for (int k = 0; k <= continuity; ++k) {
    state.push_back(trajectory.derivative(t, k));
  }
  return state;
}

/// First sampled time in [from, to] at which the robot shape intersects an obstacle of `map`,
/// or NaN when none does.
inline double firstObstacleHit(const splines::PiecewiseBezier& trajectory,
                               const geometry::AlignedBox& shape, const map::ObstacleMap& map,
                               double from, double to) {
  for (double t = from; t <= to + 1e-12; t += kCheckStep) {
    if (map.anyIntersecting(shape.translated(trajectory.eval(t)))) {
      return t;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Largest sampled |f^(k)(t)| / gamma_k over k and t.
inline double worstLimitRatio(const splines::PiecewiseBezier& trajectory,
                              const std::vector<double>& limits) {
  double worst = 0.0;
  for (double t = 0.0; t <= trajectory.duration() + 1e-12; t += kCheckStep) {
    for (std::size_t k = 1; k <= limits.size(); ++k) {
      worst = std::max(worst, trajectory.derivative(t, static_cast<int>(k)).norm() / limits[k - 1]);
    }
  }
  return worst;
}

}  // namespace mrnav::planning::testing
