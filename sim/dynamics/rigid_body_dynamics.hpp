#pragma once
/// Rigid-body dynamics (Bullet, double precision): one rigid body per quadrotor driven by
/// per-motor angular speed commands through the motor-speed plugin (motor_model.hpp), gravity,
/// the map's static obstacles as merged static boxes (box_merge.hpp), an optional floor plane,
/// and the dynamic obstacles as kinematic bodies moved by their behaviour models
/// (dynamic_obstacles.hpp). Fixed step (1 kHz by default), deterministic for a seed. A robot
/// whose motor commands stop arriving for command_timeout_s ramps its motor commands down to
/// the safe descent: equal speeds whose thrust is descent_thrust_ratio of its weight. Bodies
/// collide physically (contact response); collision *accounting* is the stepper's, with the
/// shared metrics (metrics/metrics.hpp). Checkpointable (Dynamics::saveState). docs/physics.md.

#include <memory>
#include <string>
#include <vector>

#include "control/quadrotor_params.hpp"
#include "core/config.hpp"
#include "dynamics/dynamic_obstacles.hpp"
#include "dynamics/dynamics.hpp"
#include "dynamics/motor_model.hpp"

namespace mrnav::sim {

/// `stack.world.rigid_body`.
struct RigidBodyConfig {
  double step_s{0.001};  ///< fixed physics step [s], in (0, 0.01]
  /// Vehicle of every robot unless `vehicles` is given (AscTec Hummingbird defaults).
  control::QuadrotorParams vehicle;
  /// One vehicle per robot, in robot id order (heterogeneous teams); empty = `vehicle` for all.
  std::vector<control::QuadrotorParams> vehicles;
  /// Sim time without a motor command after which a robot enters the safe descent [s], > 0.
  double command_timeout_s{0.1};
  /// Time over which the motor commands ramp from the last command to the descent speeds [s], >= 0.
  double ramp_down_s{0.5};
  /// Thrust of the safe descent as a fraction of the weight, in [0, 1).
  double descent_thrust_ratio{0.9};
  /// A static floor plane at the workspace's minimum z.
  bool floor{true};
  /// Bullet collision margin of every shape [m], in (0, 0.04].
  double collision_margin{0.001};
  double friction{0.5};     ///< contact friction coefficient, >= 0
  double restitution{0.1};  ///< contact restitution, in [0, 1]

  template <class V>
  void visitFields(V& v) {
    v("step_s", step_s, "fixed physics step [s], in (0, 0.01]");
    v("vehicle", vehicle, "vehicle parameters of every robot (QuadrotorParams)");
    v("vehicles", vehicles, "one vehicle per robot in id order; empty = vehicle for all");
    v("command_timeout_s", command_timeout_s, "sim time without motor command before the safe descent [s], > 0");
    v("ramp_down_s", ramp_down_s, "ramp from the last command to the descent speeds [s], >= 0");
    v("descent_thrust_ratio", descent_thrust_ratio, "descent thrust / weight, in [0, 1)");
    v("floor", floor, "static floor plane at the workspace minimum z");
    v("collision_margin", collision_margin, "Bullet collision margin [m], in (0, 0.04]");
    v("friction", friction, "contact friction coefficient, >= 0");
    v("restitution", restitution, "contact restitution, in [0, 1]");
  }
  void validate(core::Violations& out, const std::string& path) const;
  /// The vehicle of robot i (`vehicles[i]` or `vehicle`).
  [[nodiscard]] const control::QuadrotorParams& vehicleOf(std::size_t i) const;
};

/// One quadrotor of the rigid-body world.
struct RigidBodyRobot {
  Vector3 start{Vector3::Zero()};  ///< initial centre of mass, at rest, level [m]
  geometry::AlignedBox shape;      ///< collision box relative to the centre of mass [m]
  control::QuadrotorParams params;
};

/// The static scene.
struct StaticScene {
  std::vector<geometry::AlignedBox> boxes;  ///< static obstacle boxes (merged) [m]
  bool floor{false};                        ///< add a floor plane at floor_z
  double floor_z{0.0};                      ///< [m]
};

class RigidBodyDynamics final : public Dynamics {
 public:
  /// Every robot starts level at rest with its motors at hover speed and hover commanded (as if
  /// a command had arrived at t = 0); each uses its own `params` (config.vehicle and
  /// config.vehicles are read by makeDynamics). Throws core::ConfigError for an invalid config
  /// or vehicle.
  RigidBodyDynamics(const RigidBodyConfig& config, std::vector<RigidBodyRobot> robots, const StaticScene& scene,
                    ObstacleSwarm obstacles = {});
  ~RigidBodyDynamics() override;

  [[nodiscard]] DynamicsKind kind() const override { return DynamicsKind::kRigidBody; }
  [[nodiscard]] CommandKind commandKind() const override { return CommandKind::kMotorSpeeds; }
  [[nodiscard]] double time() const override;
  [[nodiscard]] const std::vector<ObstacleState>& obstacles() const override;
  /// max |v| + a_max (until - time()) over the robots (a_max = full thrust / mass + g) and the
  /// obstacles' speed.
  [[nodiscard]] double speedBound(double until) const override;
  /// Motor speeds of robot i [rad/s].
  [[nodiscard]] const RotorSpeeds& motorSpeeds(std::size_t i) const;
  /// Whether robot i is in the safe descent (throws std::out_of_range).
  [[nodiscard]] bool commandsTimedOut(std::size_t i) const override;
  /// Steps taken so far.
  [[nodiscard]] std::int64_t steps() const;
  [[nodiscard]] const RigidBodyConfig& config() const;

 protected:
  CommandOutcome doCommand(std::size_t robot, RobotCommand command) override;
  /// Takes fixed steps while the next step ends at or before t (+1e-9 s).
  void doAdvanceTo(double t) override;
  [[nodiscard]] RobotState doRobot(std::size_t i) const override;
  /// Step count and step_s; per vehicle its pose (origin and rotation matrix as Bullet holds
  /// them), linear and angular velocity, motor speeds, last command and its time, safe-descent
  /// state (start, ramp origin), the velocity and acceleration of the last step; the obstacle
  /// swarm (the kinematic bodies are placed from it). Bullet's contact manifolds (the solver's
  /// warm-start impulses) are not part of it: a restored world starts without them
  /// (docs/physics.md, "Checkpoints").
  [[nodiscard]] nlohmann::json doSaveState() const override;
  void doRestoreState(const nlohmann::json& state) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrnav::sim
