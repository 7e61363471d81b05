#pragma once
/// The communication model of Sec. 6.4.1.5 / Sec. 5.6 (exponential delay with mean delta,
/// Bernoulli drop with probability kappa, re-ordering from the random delays), as parameters
/// read from participant properties and as a seeded per-participant decision source.
/// Pure C++: no Fast DDS here (the transport in impaired_transport.hpp applies the decisions).

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>

#include "comm/link_impairment.hpp"

namespace mrnav::dds {

/// Property names a participant profile uses to request an impaired link (docs/links.md).
namespace link_property {
inline constexpr const char* kPrefix = "mrnav.link.";
/// kappa, probability that an outgoing message (datagram) is dropped, in [0, 1].
inline constexpr const char* kDropProbability = "mrnav.link.drop_probability";
/// delta, mean of the exponential delay of every message that is not dropped [s], in [0, 3600].
inline constexpr const char* kDelayMean = "mrnav.link.delay_mean_s";
/// Seed of the participant's random stream (unsigned 64-bit integer); mixed with the
/// participant's seed salt.
inline constexpr const char* kSeed = "mrnav.link.seed";
/// "true" impairs discovery (SPDP/SEDP/WLP) traffic too; default "false".
inline constexpr const char* kImpairDiscovery = "mrnav.link.impair_discovery";
/// Bound on datagrams waiting in the delay line (older ones are kept, new ones dropped and
/// counted as overflow), in [1, 10^7]; default 100000.
inline constexpr const char* kMaxPending = "mrnav.link.max_pending";
}  // namespace link_property

/// Parameters of one impaired link (one sending participant).
struct LinkModel {
  double drop_probability{0.0};     ///< kappa, in [0, 1]
  double delay_mean_s{0.0};         ///< delta [s], in [0, 3600]; 0 = no delay
  std::uint64_t seed{0};            ///< seed of the random stream (already mixed with the salt)
  bool impair_discovery{false};     ///< also impair builtin (discovery) traffic
  std::size_t max_pending{100000};  ///< delay-line capacity [datagrams]

  friend bool operator==(const LinkModel& a, const LinkModel& b) {
    return a.drop_probability == b.drop_probability && a.delay_mean_s == b.delay_mean_s &&
           a.seed == b.seed && a.impair_discovery == b.impair_discovery &&
           a.max_pending == b.max_pending;
  }
};

/// Reads a LinkModel from `mrnav.link.*` properties. Returns nullopt when no property starts
/// with `mrnav.link.` (a clean link). Throws core::ConfigError listing every violation: unknown
/// `mrnav.link.*` key, unparsable or out-of-range value. Without `mrnav.link.seed` the seed is
/// drawn from std::random_device. The effective seed is mixSeed(seed, seed_salt).
[[nodiscard]] std::optional<LinkModel> parseLinkModel(
    const std::map<std::string, std::string>& properties, std::uint64_t seed_salt);

/// comm::mixSeed (SplitMix64 finaliser), so that participants sharing one profile (e.g. one per
/// robot, salt = robot id) get independent streams.
using comm::mixSeed;

using comm::LinkDecision;

/// Seeded source of LinkDecisions for one link (comm::LinkImpairment with the model's kappa,
/// delta and seed); not thread-safe (the transport serialises calls).
class LinkImpairment {
 public:
  explicit LinkImpairment(const LinkModel& model);
  /// Drop with probability kappa; otherwise a delay ~ Exp(mean delta) (0 when delta = 0).
  [[nodiscard]] LinkDecision next() { return impairment_.next(); }
  [[nodiscard]] const LinkModel& model() const { return model_; }

 private:
  LinkModel model_;
  comm::LinkImpairment impairment_;
};

/// Counters of one impaired transport (one participant); snapshot of LinkCounters.
struct LinkStatistics {
  std::uint64_t datagrams{0};              ///< impaired messages offered to the link (one per send)
  std::uint64_t passed_discovery{0};       ///< not impaired because builtin traffic is exempt
  std::uint64_t dropped{0};                ///< dropped by the model (kappa)
  std::uint64_t delayed{0};                ///< queued in the delay line (delta > 0)
  std::uint64_t sent{0};                   ///< handed to UDP (immediately or after the delay)
  std::uint64_t overflow{0};               ///< dropped because the delay line was full
  std::uint64_t discarded_at_shutdown{0};  ///< still queued when the participant closed
  double delay_sum_s{0.0};                 ///< sum of the sampled delays of queued datagrams [s]
};

/// Thread-safe counters behind LinkStatistics, shared by the transport and its participant.
class LinkCounters {
 public:
  void addDatagram() { datagrams_.fetch_add(1, std::memory_order_relaxed); }
  void addPassedDiscovery() { passed_discovery_.fetch_add(1, std::memory_order_relaxed); }
  void addDropped() { dropped_.fetch_add(1, std::memory_order_relaxed); }
  void addDelayed(double delay_s);
  void addSent() { sent_.fetch_add(1, std::memory_order_relaxed); }
  void addOverflow() { overflow_.fetch_add(1, std::memory_order_relaxed); }
  void addDiscarded(std::uint64_t n) { discarded_.fetch_add(n, std::memory_order_relaxed); }
  [[nodiscard]] LinkStatistics snapshot() const;

 private:
  std::atomic<std::uint64_t> datagrams_{0};
  std::atomic<std::uint64_t> passed_discovery_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> delayed_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::uint64_t> discarded_{0};
  std::atomic<std::uint64_t> delay_sum_ns_{0};
};

}  // namespace mrnav::dds
