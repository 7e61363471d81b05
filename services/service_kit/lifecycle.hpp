#pragma once
/// Lifecycle reporting (conventions, "Logging"; idl/events.idl): every step is logged at info
/// and published on the lifecycle topic, where the recorder picks it up.

#include "core/types.hpp"
#include "dds/participant.hpp"
#include "dds/samples.hpp"
#include "dds/writer.hpp"

#include <optional>
#include <string>

namespace mrnav::service_kit {

/// Publishes LifecycleEvent samples of one process. Identity type.
class Lifecycle {
 public:
  /// Creates the lifecycle writer (signal QoS). Throws dds::ProfileError or dds::DdsError.
  Lifecycle(const dds::Participant& participant, std::string process, std::optional<RobotId> robot);

  /// Logs `state` with `detail` and publishes it (wall-time stamp).
  void report(dds::LifecycleState state, const std::string& detail);
  /// Waits up to `timeout` for `count` lifecycle readers (e.g. the recorder) to match.
  bool waitForReaders(std::int32_t count, std::chrono::nanoseconds timeout);
  /// The lifecycle writer (matching status).
  [[nodiscard]] const dds::Writer<msgs::LifecycleEvent>& writer() const { return writer_; }

 private:
  std::string process_;
  std::optional<RobotId> robot_;
  dds::Writer<msgs::LifecycleEvent> writer_;
};

}  // namespace mrnav::service_kit
