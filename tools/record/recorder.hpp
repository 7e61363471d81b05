#pragma once
/// The recorder process (architecture.md, "Observability"): subscribes to every topic of the
/// stack and writes one JSON line per received sample,
///   {"topic": ..., "recv_wall_s": ..., "recv_sim_s": ..., "sample": {...}}
/// (recv_sim_s = newest clock stamp received so far), and a final
///   {"topic": "mrnav/recorder", "statistics": {<topic>: {"accepted", "rejected", ...}}}
/// line. tools/report turns a recording into summary.json.

#include "dds/participant.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"

#include <nlohmann/json.hpp>

#include "record/sinks.hpp"

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace mrnav::record {

/// One subscribed topic, type-erased. Identity type.
class TopicTap {
 public:
  virtual ~TopicTap() = default;
  /// Passes every queued sample to `sink`; returns how many.
  virtual std::size_t drain(RecordingSink& sink, double recv_wall_s, double& latest_sim_s) = 0;
  /// Counters of the tap's reader as JSON.
  [[nodiscard]] virtual nlohmann::json statistics() const = 0;
  /// Checks the reader's counters (first match, rejections).
  virtual void observe(service_kit::EndpointMonitor& monitor) const = 0;
  [[nodiscard]] virtual const std::string& topic() const = 0;
};

/// The recorder service. Identity type; the constructor creates the participant and one reader
/// per topic; `sink` receives the samples (`description` names it in the log).
class Recorder {
 public:
  /// `start_sim_s`: the clock until the first tick arrives (a restarted recorder continues the
  /// recording's recv_sim_s).
  Recorder(service_kit::ServiceContext& context, std::unique_ptr<RecordingSink> sink,
           std::string description, double start_sim_s = 0.0);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Records until SIGINT/SIGTERM; returns the exit code.
  [[nodiscard]] int run();

 private:
  std::size_t drainAll();

  service_kit::ServiceContext& context_;
  std::unique_ptr<RecordingSink> sink_;
  std::string description_;
  dds::Participant participant_;
  std::shared_ptr<dds::Notifier> notifier_;
  std::vector<std::unique_ptr<TopicTap>> taps_;
  service_kit::EndpointMonitor monitor_;
  double latest_sim_s_{0.0};
  std::uint64_t lines_{0};
};

}  // namespace mrnav::record
