#pragma once
/// The planner's record of the trajectories it published, used for environment projection
/// (App. C.5.1): from the own odometry it infers which of its trajectories the world executes
/// and predicts the state at the next activation time along it (open loop), or from the
/// odometry alone when none matches (closed loop).

#include "dds/samples.hpp"
#include "service_kit/timed_trajectory.hpp"

#include <cstddef>
#include <deque>
#include <vector>

namespace mrnav::mhp {

/// How the initial state of a planning iteration was obtained.
enum class Projection { kOpenLoop, kClosedLoop };
[[nodiscard]] const char* toString(Projection p);

/// Predicted initial state of one planning iteration.
struct ProjectedState {
  std::vector<Vector3> state;          ///< derivatives 0..continuity at the activation time
  splines::PiecewiseBezier previous;   ///< executed trajectory re-based to the activation time
  Projection projection{Projection::kClosedLoop};
};

/// Published trajectories in activation order (bounded). Not thread-safe.
class PlanHistory {
 public:
  /// Keeps the newest `capacity` trajectories.
  explicit PlanHistory(std::size_t capacity = 16) : capacity_(capacity) {}

  /// Records a published trajectory (activation times must increase).
  void add(service_kit::TimedTrajectory trajectory);
  /// The state at `activation_s` given the latest own odometry: along the published trajectory
  /// in effect at `activation_s` when the odometry matches what the history predicts for its
  /// stamp within `tolerance_m`; along an older published trajectory that matches (newer ones are
  /// forgotten as discarded by the world); otherwise odometry extrapolated at constant velocity.
  [[nodiscard]] ProjectedState project(const dds::OdometrySample& odometry, double activation_s,
                                       int continuity, double tolerance_m);
  /// Trajectories currently kept.
  [[nodiscard]] std::size_t size() const { return plans_.size(); }

 private:
  [[nodiscard]] const service_kit::TimedTrajectory* inEffect(double t) const;
  std::size_t capacity_;
  std::deque<service_kit::TimedTrajectory> plans_;
};

}  // namespace mrnav::mhp
