#pragma once
/// The world dynamics seam (architecture.md "Seams"; conventions.md "Dynamics behind one small
/// interface"): a Dynamics owns the state of every robot and dynamic obstacle, takes per-robot
/// commands (its input), advances the state in time (its discrete update) and exposes the state
/// (its output). Who steps it - the world process (services/world) or the batch lab - owns time,
/// I/O and metrics. Implementations: KinematicDynamics (robots follow their active trajectory
/// exactly) and RigidBodyDynamics (Bullet quadrotors driven by motor speeds). docs/physics.md.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "planning/timed_trajectory.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::sim {

/// Which dynamics a world runs (`stack.world.dynamics`, the lab's `simulation.dynamics`): one
/// vocabulary, defined with the scenario.
using DynamicsKind = scenario::DynamicsKind;
using scenario::parseEnum;
using scenario::toString;

/// One robot's state (the Odometry content).
struct RobotState {
  Vector3 position{Vector3::Zero()};                               ///< centre of mass [m], world
  Vector3 velocity{Vector3::Zero()};                               ///< [m/s], world
  Vector3 acceleration{Vector3::Zero()};                           ///< [m/s^2], world
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< body -> world, unit
  Vector3 angular_velocity{Vector3::Zero()};                       ///< [rad/s], body frame
};

/// One dynamic obstacle's shape and state.
struct ObstacleState {
  std::uint32_t id{0};                ///< stable within the world
  geometry::AlignedBox shape;         ///< shape at the origin [m], world axes
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
  /// Occupied region shape + position.
  [[nodiscard]] geometry::AlignedBox occupied() const { return shape.translated(position); }
};

/// Per-motor angular speed command of one quadrotor [rad/s], motor order of
/// control::QuadrotorParams (front, left, back, right).
struct MotorSpeedsCommand {
  std::array<double, 4> speeds{};
};

/// A command to one robot: the trajectory it is to follow (kinematic) or its motor speeds
/// (rigid body).
using RobotCommand = std::variant<planning::TimedTrajectory, MotorSpeedsCommand>;

/// What a dynamics consumes.
enum class CommandKind { kTrajectory, kMotorSpeeds };
[[nodiscard]] const char* toString(CommandKind kind);

/// What became of one command.
enum class CommandOutcome {
  kAccepted,
  kLate,          ///< a trajectory whose activation time has passed (App. C.5.2): discarded
  kWrongKind,     ///< e.g. motor speeds given to the kinematic dynamics
  kInvalid,       ///< unknown robot, empty trajectory, non-finite or negative speed
};
[[nodiscard]] const char* toString(CommandOutcome outcome);

/// Something a dynamics reports for the stepper to log and count.
struct DynamicsNotice {
  enum class Kind {
    kCommandTimeout,  ///< no command for command_timeout_s: motors ramp down to the safe descent
    kCommandResumed,  ///< commands arrive again after a timeout
  };
  Kind kind{Kind::kCommandTimeout};
  std::size_t robot{0};
  double time{0.0};  ///< [s]
};
[[nodiscard]] const char* toString(DynamicsNotice::Kind kind);

/// Counters of everything a dynamics received or did.
struct DynamicsCounters {
  std::uint64_t accepted{0};
  std::uint64_t late{0};
  std::uint64_t wrong_kind{0};
  std::uint64_t invalid{0};
  std::uint64_t activated{0};         ///< trajectories that became active (kinematic)
  std::uint64_t command_timeouts{0};  ///< robots entering the safe descent (rigid body)
  std::uint64_t command_resumes{0};   ///< robots leaving it (rigid body)
};

/// A checkpoint state that cannot be read or does not fit the dynamics it is restored into; the
/// message names the field and the reason.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The interface. Identity type. Public functions check their arguments and count rejections;
/// implementations override the protected do*() functions (Drake's non-virtual interface).
class Dynamics {
 public:
  virtual ~Dynamics() = default;
  Dynamics(const Dynamics&) = delete;
  Dynamics& operator=(const Dynamics&) = delete;

  [[nodiscard]] virtual DynamicsKind kind() const = 0;
  /// The command alternative this dynamics consumes.
  [[nodiscard]] virtual CommandKind commandKind() const = 0;
  [[nodiscard]] std::size_t robotCount() const { return robot_count_; }
  /// Current time [s] (0 at construction).
  [[nodiscard]] virtual double time() const = 0;

  /// Input: hands `command` to robot `robot` at time(). Invalid, wrongly typed and late
  /// commands are rejected and counted, never thrown.
  CommandOutcome command(std::size_t robot, RobotCommand command);
  /// Update: advances every robot and obstacle to `t` (>= time(); rigid-body dynamics stop at
  /// the last fixed step <= t). Throws std::invalid_argument when t < time() or t is not finite.
  void advanceTo(double t);
  /// Output: robot i at time() (throws std::out_of_range for a bad index).
  [[nodiscard]] RobotState robot(std::size_t i) const;
  /// Output: every dynamic obstacle at time().
  [[nodiscard]] virtual const std::vector<ObstacleState>& obstacles() const = 0;
  /// Bound on the speed of any robot or obstacle over [time(), until] [m/s], for the stepper's
  /// collision sampling (metrics are sampled at most collision_sample_distance apart).
  [[nodiscard]] virtual double speedBound(double until) const = 0;
  /// Whether robot i's commands have timed out, so that it runs its fallback (the rigid-body
  /// safe descent) until commands resume; always false for the kinematic dynamics.
  [[nodiscard]] virtual bool commandsTimedOut(std::size_t i) const = 0;
  /// Notices since the last call, oldest first.
  [[nodiscard]] std::vector<DynamicsNotice> takeNotices();
  [[nodiscard]] const DynamicsCounters& counters() const { return counters_; }

  /// Checkpoint (docs/faults.md, "A restarted world"): everything a dynamics built from the same
  /// scenario and seed needs to continue from time() as this one does, as JSON
  /// {"kind", "robot_count", "counters", "state"}; "state" is the implementation's own
  /// (doSaveState). Numbers are written with round-trip precision.
  [[nodiscard]] nlohmann::json saveState() const;
  /// Replaces the state by a saveState() of a dynamics built from the same scenario and seed.
  /// All or nothing: on any error (another kind or robot count, a missing, malformed or
  /// non-finite field, a state that does not fit the scenario) it throws CheckpointError naming
  /// the field and leaves the dynamics unchanged. Pending notices are dropped.
  void restoreState(const nlohmann::json& state);

 protected:
  explicit Dynamics(std::size_t robot_count) : robot_count_(robot_count) {}
  /// Receives a command of commandKind() for a valid robot; returns kAccepted, kLate or kInvalid.
  virtual CommandOutcome doCommand(std::size_t robot, RobotCommand command) = 0;
  virtual void doAdvanceTo(double t) = 0;
  [[nodiscard]] virtual RobotState doRobot(std::size_t i) const = 0;
  /// The implementation's state (saveState's "state").
  [[nodiscard]] virtual nlohmann::json doSaveState() const = 0;
  /// Restores doSaveState's form, all or nothing (throws CheckpointError naming the field under
  /// "dynamics.state"); the counters are restored by restoreState.
  virtual void doRestoreState(const nlohmann::json& state) = 0;
  void notify(DynamicsNotice notice);
  DynamicsCounters counters_;

 private:
  std::size_t robot_count_;
  std::vector<DynamicsNotice> notices_;
};

}  // namespace mrnav::sim
