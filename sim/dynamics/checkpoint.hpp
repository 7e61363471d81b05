#pragma once
/// World checkpoints (docs/faults.md, "A restarted world"): the state of the world dynamics as
/// JSON, so that a restarted world process continues the running scenario instead of starting
/// over. A checkpoint holds the dynamics' time and counters, every robot's executed motion (rest
/// position, active trajectory, queued trajectories) and every dynamic obstacle's state (position,
/// velocity, next decision instant, and the swarm's random engine). The obstacles' behaviour
/// models are not stored: they are redrawn from the scenario and seed, which the stepper checks
/// against the checkpoint. The kinematic dynamics are checkpointable; the rigid-body dynamics
/// (Bullet's solver state) are not.

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "dynamics/dynamics.hpp"
#include "planning/timed_trajectory.hpp"

namespace mrnav::sim {

/// A checkpoint that cannot be read or does not fit the dynamics it is restored into.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Version of the checkpoint layout written by saveDynamics and the world.
inline constexpr int kCheckpointVersion = 1;

/// Whether `dynamics` can be saved and restored (the kinematic dynamics).
[[nodiscard]] bool checkpointable(const Dynamics& dynamics);

/// The state of `dynamics` (throws CheckpointError when it is not checkpointable). Numbers are
/// written with round-trip precision, so a restored state equals the saved one exactly.
[[nodiscard]] nlohmann::json saveDynamics(const Dynamics& dynamics);

/// Replaces the state of `dynamics` (built from the same scenario and seed) by `state`. All or
/// nothing: on any error (wrong dynamics kind, robot or obstacle count, obstacle ids, missing or
/// non-finite numbers, an empty or malformed trajectory, an unreadable random engine state) it
/// throws CheckpointError naming the field and leaves `dynamics` unchanged.
void restoreDynamics(Dynamics& dynamics, const nlohmann::json& state);

/// JSON form of a timed trajectory (activation, plan id, speed bound, Bezier pieces).
[[nodiscard]] nlohmann::json trajectoryToJson(const planning::TimedTrajectory& trajectory);
/// Inverse of trajectoryToJson; throws CheckpointError for a malformed or empty trajectory.
[[nodiscard]] planning::TimedTrajectory trajectoryFromJson(const nlohmann::json& j);

/// Writes `content` to `path` atomically: to `path`.tmp, then renamed over `path`, so a reader
/// (or a process killed mid-write) never sees a partial file. Throws std::runtime_error on I/O
/// failure.
void writeCheckpointFile(const std::string& path, const nlohmann::json& content);

/// Reads a checkpoint file; throws CheckpointError when it cannot be read, is not JSON, is not a
/// checkpoint ("format": "mrnav-world-checkpoint") or has another version.
[[nodiscard]] nlohmann::json readCheckpointFile(const std::string& path);

}  // namespace mrnav::sim
