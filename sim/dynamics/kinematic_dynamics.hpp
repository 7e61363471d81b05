#pragma once
/// Kinematic dynamics: every robot follows its active reference trajectory exactly (App. C.5.2,
/// the KINEMATIC world mode of architecture.md). A trajectory becomes active at its activation
/// time; one handed over after its activation time is late and discarded; the end of the active
/// trajectory is held at rest. Dynamic obstacles move by their behaviour models
/// (ObstacleSwarm). docs/physics.md.

#include <vector>

#include "dynamics/dynamic_obstacles.hpp"
#include "dynamics/dynamics.hpp"
#include "dynamics/robot_motion.hpp"

namespace mrnav::sim {

class KinematicDynamics final : public Dynamics {
 public:
  /// Robots at rest at `starts`; obstacles from `obstacles` (whose time must be 0).
  explicit KinematicDynamics(const Points& starts, ObstacleSwarm obstacles = {});

  [[nodiscard]] DynamicsKind kind() const override { return DynamicsKind::kKinematic; }
  [[nodiscard]] CommandKind commandKind() const override { return CommandKind::kTrajectory; }
  [[nodiscard]] double time() const override { return time_; }
  [[nodiscard]] const std::vector<ObstacleState>& obstacles() const override { return obstacles_.states(); }
  /// The largest speed bound of the trajectories active or due by `until`, and of the obstacles.
  [[nodiscard]] double speedBound(double until) const override;
  [[nodiscard]] bool commandsTimedOut(std::size_t /*i*/) const override { return false; }
  /// The motion of robot i (throws std::out_of_range).
  [[nodiscard]] const RobotMotion& motion(std::size_t i) const { return motions_.at(i); }

 protected:
  /// A trajectory with activation_s < time() - 1e-9 is late; otherwise it is queued and, when
  /// its activation time is now, activated at once.
  CommandOutcome doCommand(std::size_t robot, RobotCommand command) override;
  /// Activates, per robot, the newest queued trajectory due by t.
  void doAdvanceTo(double t) override;
  [[nodiscard]] RobotState doRobot(std::size_t i) const override;
  /// Time, per robot the rest position, active and queued trajectories, and the obstacles.
  [[nodiscard]] nlohmann::json doSaveState() const override;
  void doRestoreState(const nlohmann::json& state) override;

 private:
  std::vector<RobotMotion> motions_;
  ObstacleSwarm obstacles_;
  double time_{0.0};
};

}  // namespace mrnav::sim
