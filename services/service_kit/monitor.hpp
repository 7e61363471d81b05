#pragma once
/// Endpoint monitoring for services (conventions, "Logging"): the first match of every reader and
/// writer at info, incompatible QoS and rejected inbound samples at warn, rate-limited per
/// endpoint because it is called from the main loop.

#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "service_kit/logging.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace mrnav::service_kit {

/// Identity type; not thread-safe (call from the service's loop thread).
class EndpointMonitor {
 public:
  explicit EndpointMonitor(std::chrono::steady_clock::duration warn_interval = std::chrono::seconds(5))
      : warn_interval_(warn_interval) {}
  EndpointMonitor(const EndpointMonitor&) = delete;
  EndpointMonitor& operator=(const EndpointMonitor&) = delete;

  /// Checks one reader's counters (first match, incompatible QoS, new rejections).
  void observeReader(const std::string& topic, const dds::ReaderStatistics& stats);
  /// Checks one writer's counters (first match, incompatible QoS).
  void observeWriter(const std::string& topic, const dds::EndpointStatus& status);

  /// observeReader() for a typed reader.
  template <class Msg>
  void observe(const dds::Reader<Msg>& reader) {
    observeReader(reader.topic(), reader.statistics());
  }
  /// observeWriter() for a typed writer.
  template <class Msg>
  void observe(const dds::Writer<Msg>& writer) {
    observeWriter(writer.topic(), writer.status());
  }

  /// Inbound samples rejected over all observed readers so far.
  [[nodiscard]] std::uint64_t rejectedTotal() const;

 private:
  struct Entry {
    bool matched_once{false};
    std::uint64_t incompatible_seen{0};
    std::uint64_t rejected_seen{0};
    std::uint64_t rejected_unreported{0};
    RateLimiter limiter;
  };
  Entry& entry(const std::string& key);
  void observeCommon(Entry& e, const std::string& key, const dds::EndpointStatus& status);

  std::chrono::steady_clock::duration warn_interval_;
  std::map<std::string, Entry> entries_;
};

}  // namespace mrnav::service_kit
