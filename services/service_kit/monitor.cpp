#include "service_kit/monitor.hpp"

#include <spdlog/spdlog.h>

#include <sstream>

namespace mrnav::service_kit {

EndpointMonitor::Entry& EndpointMonitor::entry(const std::string& key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    it = entries_.emplace(key, Entry{false, 0, 0, 0, RateLimiter(warn_interval_)}).first;
  }
  return it->second;
}

void EndpointMonitor::observeCommon(Entry& e, const std::string& key, const dds::EndpointStatus& status) {
  if (!e.matched_once && status.matched > 0) {
    e.matched_once = true;
    spdlog::info("first match: {} ({} remote endpoint(s))", key, status.matched);
  }
  if (status.incompatible_qos > e.incompatible_seen) {
    spdlog::warn("{}: {} remote endpoint(s) rejected for incompatible QoS (check deploy/qos profiles)",
                 key, status.incompatible_qos - e.incompatible_seen);
    e.incompatible_seen = status.incompatible_qos;
  }
}

void EndpointMonitor::observeReader(const std::string& topic, const dds::ReaderStatistics& stats) {
  const std::string key = "reader " + topic;
  Entry& e = entry(key);
  observeCommon(e, key, stats.endpoint);
  const std::uint64_t total = stats.rejections.total();
  if (total <= e.rejected_seen) {
    return;
  }
  e.rejected_unreported += total - e.rejected_seen;
  e.rejected_seen = total;
  if (!e.limiter.allow()) {
    return;
  }
  std::ostringstream reasons;
  for (std::size_t r = 0; r < dds::kRejectReasonCount; ++r) {
    const auto reason = static_cast<dds::RejectReason>(r);
    const std::uint64_t n = stats.rejections.count(reason);
    if (n > 0) {
      reasons << (reasons.tellp() > 0 ? ", " : "") << dds::toString(reason) << " " << n;
    }
  }
  spdlog::warn("{}: rejected {} inbound sample(s) (total {}: {}); last: {}", key,
               e.rejected_unreported, total, reasons.str(), stats.rejections.last_detail);
  e.rejected_unreported = 0;
}

void EndpointMonitor::observeWriter(const std::string& topic, const dds::EndpointStatus& status) {
  const std::string key = "writer " + topic;
  observeCommon(entry(key), key, status);
}

std::uint64_t EndpointMonitor::rejectedTotal() const {
  std::uint64_t total = 0;
  for (const auto& [key, e] : entries_) {
    total += e.rejected_seen;
  }
  return total;
}

}  // namespace mrnav::service_kit
