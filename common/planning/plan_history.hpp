#pragma once
/// A planner's record of the trajectories it published, used for environment projection
/// (App. C.5.1): from the own measured state it infers which of its trajectories the vehicle
/// executes and predicts the state at the next activation time along it (open loop), or from the
/// measurement alone when none matches (closed loop).

#include "planning/timed_trajectory.hpp"

#include <cstddef>
#include <deque>
#include <vector>

namespace mrnav::planning {

/// How the initial state of a planning iteration was obtained.
enum class Projection { kOpenLoop, kClosedLoop };
[[nodiscard]] const char* toString(Projection p);

/// Predicted initial state of one planning iteration.
struct ProjectedState {
  std::vector<Vector3> state;          ///< derivatives 0..continuity at the activation time
  splines::PiecewiseBezier previous;   ///< executed trajectory re-based to the activation time
  Projection projection{Projection::kClosedLoop};
};

/// The own measured state (odometry) at time `stamp_s`.
struct MeasuredState {
  double stamp_s{0.0};                ///< [s], clock of the run
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
};

/// Published trajectories in activation order (bounded). Not thread-safe.
class PlanHistory {
 public:
  /// Keeps the newest `capacity` trajectories.
  explicit PlanHistory(std::size_t capacity = 16) : capacity_(capacity) {}

  /// Records a published trajectory (activation times must increase).
  void add(TimedTrajectory trajectory);
  /// The state at `activation_s` given the latest own measurement: along the published
  /// trajectory in effect at `activation_s` when the measurement matches what the history
  /// predicts for its stamp within `tolerance_m` (the vehicle follows its plans); along an older
  /// published trajectory that matches (newer ones are forgotten as discarded, App. C.5.2);
  /// otherwise the measurement extrapolated at constant velocity. `tolerance_m` is the tracking
  /// error still counted as following (exact for the kinematic world, the controller's tracking
  /// error for rigid bodies).
  [[nodiscard]] ProjectedState project(const MeasuredState& measured, double activation_s,
                                       int continuity, double tolerance_m);
  /// Trajectories currently kept.
  [[nodiscard]] std::size_t size() const { return plans_.size(); }

 private:
  [[nodiscard]] const TimedTrajectory* inEffect(double t) const;
  std::size_t capacity_;
  std::deque<TimedTrajectory> plans_;
};

}  // namespace mrnav::planning
