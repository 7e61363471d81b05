#pragma once
/// Where mrnav-record writes what it receives (docs/deploy.md "Recordings", docs/viewer.md):
/// JSON lines (recording.jsonl) and/or an MCAP file with one JSON channel per topic (a JSON
/// schema inferred from the topic's first sample) plus the derived Foxglove scene channels.

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recording/mcap_writer.hpp"
#include "recording/scene.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::record {

/// Receives every sample in arrival order. Identity type.
class RecordingSink {
 public:
  virtual ~RecordingSink() = default;
  /// One received sample (its recorder JSON form, sample_json.hpp).
  virtual void sample(const std::string& topic, double recv_wall_s, double recv_sim_s,
                      const nlohmann::json& sample) = 0;
  /// Makes what was written so far durable.
  virtual void flush() = 0;
  /// Writes the recorder's per-topic statistics and closes; throws std::runtime_error on I/O
  /// failure.
  virtual void finish(double recv_wall_s, const nlohmann::json& statistics) = 0;
};

/// A JSON schema of `example`'s structure: objects -> properties (all required), arrays -> the
/// schema of their first element, numbers, integers, strings, booleans, null.
[[nodiscard]] nlohmann::json inferJsonSchema(const nlohmann::json& example);

/// recording.jsonl: {"topic", "recv_wall_s", "recv_sim_s", "sample"} per line and a final
/// {"topic": "mrnav/recorder", "statistics": ...} line. With `append` (a restarted recorder,
/// docs/faults.md) the file is continued: a line the previous recorder left half written is
/// closed with a newline (it stays one malformed line), then a restart marker
/// {"topic": "mrnav/recorder", "recv_wall_s", "recv_sim_s", "restart": {"appended_at_byte", "cut_line"}}
/// precedes the new samples.
[[nodiscard]] std::unique_ptr<RecordingSink> makeJsonlSink(const std::string& path, bool append = false);

/// recv_sim_s of the last complete line of a JSON-lines recording that has one (0 when the file
/// is missing or has none): where a restarted recorder's clock resumes.
[[nodiscard]] double lastRecordedSimTime(const std::string& path);

/// recording.mcap: channel per topic (message encoding json, schema encoding jsonschema, schema
/// named "mrnav.<topic>"), log time = recv_sim_s, publish time = the sample's header stamp; the
/// statistics as one message on "mrnav/recorder"; the scene channels of recording/scene.hpp,
/// one frame per replanning period of the clock, drawn from the world of `scenario` and `seed`
/// (robots, obstacles), odometry, active trajectories (reference ones until the first active
/// one), separating hyperplanes, collision and goal events. `scene_json` (when not empty)
/// receives the replay page's scene when the sink finishes. Every flush() closes the open chunk.
/// With `append` (a restarted recorder, docs/faults.md) the file is continued: its torn tail is
/// dropped (recording/mcap_recovery.hpp), the scene is rebuilt from the samples it keeps, and a
/// restart marker, a message on "mrnav/recorder" (schema "mrnav.recorder.restart")
///   {"recv_wall_s", "recv_sim_s", "restart": {"appended_at_byte", "dropped_bytes", "messages_kept"}}
/// at the log time of the last kept message precedes the new samples, which reuse the file's
/// channels; the static scene is written again only if the kept part has none. Throws recording::McapFormatError for a file that cannot be continued.
[[nodiscard]] std::unique_ptr<RecordingSink> makeMcapSink(const std::string& path,
                                                          const std::string& scene_json,
                                                          const scenario::Scenario& scenario,
                                                          std::uint64_t seed, bool append = false);

/// Several sinks as one.
[[nodiscard]] std::unique_ptr<RecordingSink> fanOut(std::vector<std::unique_ptr<RecordingSink>> sinks);

}  // namespace mrnav::record
