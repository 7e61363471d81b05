#pragma once
/// What one robot of the kinematic dynamics executes (App. C.5.2): the active trajectory (its end
/// is held at rest) or, before the first one, its start position at rest; trajectories wait in a
/// queue until their activation time.

#include <optional>
#include <vector>

#include "core/types.hpp"
#include "planning/timed_trajectory.hpp"

namespace mrnav::sim {

/// Regular value type.
class RobotMotion {
 public:
  /// A robot at rest at `start`.
  explicit RobotMotion(const Vector3& start) : hold_(start) {}
  /// A robot restored from its parts (a world checkpoint, dynamics/checkpoint.hpp): the rest
  /// position before the first activation, the active trajectory and the queue (any order).
  RobotMotion(const Vector3& hold, std::optional<planning::TimedTrajectory> active,
              std::vector<planning::TimedTrajectory> pending);
  /// Queues a trajectory; drops the queued ones it supersedes (activation at or after its own,
  /// up to 1e-9 s): a newer plan for the same or an earlier instant replaces them.
  void enqueue(planning::TimedTrajectory trajectory);
  /// Activates the newest queued trajectory whose activation time is <= t (+1e-9 s) and drops
  /// the older due ones; true when one was activated.
  bool activate(double t);
  /// Derivative k of the executed position at time t (playback of the active trajectory).
  [[nodiscard]] Vector3 derivative(double t, int k) const;
  /// Speed bound of the active trajectory [m/s] (0 at rest).
  [[nodiscard]] double speedBound() const { return active_ ? active_->speed_bound : 0.0; }
  /// Largest speed bound of the active trajectory and of the queued ones due by `until` [m/s].
  [[nodiscard]] double speedBound(double until) const;
  /// The active trajectory; empty before the first activation.
  [[nodiscard]] const std::optional<planning::TimedTrajectory>& active() const { return active_; }
  /// The rest position held before the first activation.
  [[nodiscard]] const Vector3& hold() const { return hold_; }
  /// Queued trajectories, by activation time.
  [[nodiscard]] const std::vector<planning::TimedTrajectory>& pending() const { return pending_; }

 private:
  Vector3 hold_;
  std::optional<planning::TimedTrajectory> active_;
  std::vector<planning::TimedTrajectory> pending_;
};

}  // namespace mrnav::sim
