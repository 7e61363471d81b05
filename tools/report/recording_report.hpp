#pragma once
/// Turns a recording of the stack (tools/record) into the batch lab's summary.json: positions
/// from the recorded odometry feed metrics::MetricsRecorder (the lab's definitions, docs/lab.md),
/// the world's collision and goal events and the planners' final lifecycle statistics fill in
/// what odometry sampling cannot see; `stack` adds events, link delivery, end-to-end latency
/// (from publication traces) and per-process exit codes, CPU and memory.

#include "service_kit/stack_config.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace mrnav::report {

/// One lifecycle event as recorded.
struct RecordedLifecycle {
  std::string process;
  std::uint32_t robot{0};
  std::string state;
  nlohmann::json detail;  ///< parsed when the detail is JSON, the text otherwise
};

/// One collision event of the world as recorded: a contact of `kind` began (or ended) at `stamp_s`.
struct RecordedCollision {
  std::uint32_t robot{0};
  std::string kind;   ///< static_obstacle | dynamic_obstacle | teammate | workspace
  double stamp_s{0.0};
  bool ended{false};  ///< false: the contact began; true: it ended
};

/// One contact of a robot with something of `kind` over [start_s, end_s] [s].
struct ContactInterval {
  std::uint32_t robot{0};
  std::string kind;
  double start_s{0.0};
  double end_s{0.0};
};

/// The contacts the world's begin/end events describe: per (robot, kind) in stamp order, a begin
/// opens a contact unless one is open, an end closes the open one (an end without one is
/// ignored), a contact still open runs to `end_time_s`.
[[nodiscard]] std::vector<ContactInterval> contactIntervals(std::vector<RecordedCollision> events, double end_time_s);

/// Length of the union of [start, end] intervals [s].
[[nodiscard]] double unionLength(std::vector<std::pair<double, double>> intervals);

/// What the report needs from a recording.
struct Recording {
  /// Per robot id: (stamp, position) of every odometry sample, in file order.
  std::map<std::uint32_t, std::vector<std::pair<double, Vector3>>> odometry;
  /// Every collision event (begin and end), in file order.
  std::vector<RecordedCollision> collisions;
  /// (robot, stamp) of every goal event.
  std::vector<std::pair<std::uint32_t, double>> goals;
  std::vector<RecordedLifecycle> lifecycle;
  nlohmann::json recorder_statistics;  ///< the recorder's final statistics line (null if absent)
  /// Receive wall time of every (topic, robot, seq) of the odometry and reference trajectory
  /// topics, for latency.
  std::map<std::tuple<std::string, std::uint32_t, std::uint64_t>, double> receive_wall_s;
  /// Header stamp of every (topic, robot, seq) of the odometry and motor-speed topics, to pair a
  /// motor command with the odometry it answers (the safe controller stamps it so).
  std::map<std::tuple<std::string, std::uint32_t, std::uint64_t>, double> stamp_s;
  std::map<std::string, std::uint64_t> samples_per_topic;
  double first_wall_s{0.0};
  double last_wall_s{0.0};
  std::uint64_t malformed_lines{0};
  /// Restart markers of a restarted recorder (record/sinks.hpp, makeJsonlSink with append).
  std::uint64_t recorder_restarts{0};
  /// Odometry samples of a world incarnation that a restarted world, resumed from an earlier
  /// checkpoint, recorded again: the resumed world's samples replace them.
  std::uint64_t odometry_superseded{0};
};

/// Reads a JSON-lines recording; throws std::runtime_error when the file cannot be read.
[[nodiscard]] Recording readRecording(const std::string& file);

/// Latency statistics per topic from publication traces (service_kit/trace.hpp): publication to
/// the recorder's receipt; plus `odometry_to_motor_speeds`, the wall time from the world's
/// publication of an odometry sample to the controller's publication of the motor command stamped
/// with it (the control loop's latency, rigid-body runs).
[[nodiscard]] nlohmann::json latency(const Recording& recording, const std::vector<std::string>& trace_files);

/// summary.json content: the lab's keys for a one-run experiment plus `stack`. `processes` is
/// the launcher's processes.json (null when absent).
[[nodiscard]] nlohmann::json summarize(const service_kit::StackScenario& scenario, std::uint64_t seed,
                                       const std::string& scenario_file, const Recording& recording,
                                       const nlohmann::json& processes, const nlohmann::json& latency);

}  // namespace mrnav::report
