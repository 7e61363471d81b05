#include "dds/link_model.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/config.hpp"

namespace mrnav::dds {
namespace {

bool parseDouble(const std::string& text, double& out) {
  if (text.empty()) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end == text.c_str() || *end != '\0') {
    return false;
  }
  out = v;
  return true;
}

bool parseUnsigned(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.front() == '-' || text.front() == '+') {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0') {
    return false;
  }
  out = static_cast<std::uint64_t>(v);
  return true;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::optional<LinkModel> parseLinkModel(const std::map<std::string, std::string>& properties,
                                        std::uint64_t seed_salt) {
  bool any = false;
  bool has_seed = false;
  std::uint64_t seed = 0;
  LinkModel model;
  core::Violations violations;
  for (const auto& [key, value] : properties) {
    if (!startsWith(key, link_property::kPrefix)) {
      continue;
    }
    any = true;
    if (key == link_property::kDropProbability) {
      double v = 0.0;
      const bool ok = parseDouble(value, v) && std::isfinite(v) && v >= 0.0 && v <= 1.0;
      violations.require(ok, key, "a number in [0, 1]", "'" + value + "'");
      model.drop_probability = ok ? v : 0.0;
    } else if (key == link_property::kDelayMean) {
      double v = 0.0;
      const bool ok = parseDouble(value, v) && std::isfinite(v) && v >= 0.0 && v <= 3600.0;
      violations.require(ok, key, "a delay in [0, 3600] s", "'" + value + "'");
      model.delay_mean_s = ok ? v : 0.0;
    } else if (key == link_property::kSeed) {
      has_seed = parseUnsigned(value, seed);
      violations.require(has_seed, key, "an unsigned 64-bit integer", "'" + value + "'");
    } else if (key == link_property::kImpairDiscovery) {
      const bool ok = value == "true" || value == "false";
      violations.require(ok, key, "true or false", "'" + value + "'");
      model.impair_discovery = value == "true";
    } else if (key == link_property::kMaxPending) {
      std::uint64_t v = 0;
      const bool ok = parseUnsigned(value, v) && v >= 1 && v <= 10000000;
      violations.require(ok, key, "an integer in [1, 10000000]", "'" + value + "'");
      model.max_pending = ok ? static_cast<std::size_t>(v) : model.max_pending;
    } else {
      violations.add(key,
                     "unknown link property (known: drop_probability, delay_mean_s, seed, "
                     "impair_discovery, max_pending)");
    }
  }
  if (!any) {
    return std::nullopt;
  }
  violations.throwIfAny();
  if (!has_seed) {
    std::random_device device;
    seed = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  }
  model.seed = mixSeed(seed, seed_salt);
  return model;
}

LinkImpairment::LinkImpairment(const LinkModel& model)
    : model_(model),
      impairment_(model.drop_probability, model.delay_mean_s, model.seed) {}

void LinkCounters::addDelayed(double delay_s) {
  delayed_.fetch_add(1, std::memory_order_relaxed);
  delay_sum_ns_.fetch_add(static_cast<std::uint64_t>(std::llround(delay_s * 1e9)),
                          std::memory_order_relaxed);
}

LinkStatistics LinkCounters::snapshot() const {
  LinkStatistics s;
  s.datagrams = datagrams_.load(std::memory_order_relaxed);
  s.passed_discovery = passed_discovery_.load(std::memory_order_relaxed);
  s.dropped = dropped_.load(std::memory_order_relaxed);
  s.delayed = delayed_.load(std::memory_order_relaxed);
  s.sent = sent_.load(std::memory_order_relaxed);
  s.overflow = overflow_.load(std::memory_order_relaxed);
  s.discarded_at_shutdown = discarded_.load(std::memory_order_relaxed);
  s.delay_sum_s = static_cast<double>(delay_sum_ns_.load(std::memory_order_relaxed)) * 1e-9;
  return s;
}

}  // namespace mrnav::dds
