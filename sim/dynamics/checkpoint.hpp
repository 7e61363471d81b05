#pragma once
/// World checkpoint files (docs/faults.md, "A restarted world"): the world process writes its
/// dynamics' state (Dynamics::saveState: each dynamics serialises its own, the kinematic
/// trajectories or the rigid bodies, motors and command timeouts) together with its own event
/// bookkeeping as one JSON file, so that a restarted world continues the running scenario
/// instead of starting over. This header holds the file format: atomic writes and checked reads.

#include <string>

#include <nlohmann/json.hpp>

#include "dynamics/dynamics.hpp"

namespace mrnav::sim {

/// Version of the checkpoint layout written by writeCheckpointFile (2: Dynamics::saveState's
/// {"kind", "robot_count", "counters", "state"} with a rigid-body state).
inline constexpr int kCheckpointVersion = 2;

/// Writes `content` plus "format" and "version" to `path` atomically: to `path`.tmp, then
/// renamed over `path`, so a reader (or a process killed mid-write) never sees a partial file.
/// Throws std::runtime_error on I/O failure.
void writeCheckpointFile(const std::string& path, const nlohmann::json& content);

/// Reads a checkpoint file; throws CheckpointError when it cannot be read, is not JSON, is not a
/// checkpoint ("format": "mrnav-world-checkpoint") or has another version.
[[nodiscard]] nlohmann::json readCheckpointFile(const std::string& path);

}  // namespace mrnav::sim
