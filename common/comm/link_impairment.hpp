#pragma once
/// The best-effort communication model of Sec. 5.6.3 and Sec. 6.4.1.5 (docs/links.md "The
/// model"): every message a robot broadcasts is dropped with probability kappa (Bernoulli);
/// a message that is not dropped reaches every receiver after one delay drawn from an
/// exponential distribution with mean delta; re-orderings arise from the per-message delays.
/// Pure C++: the DDS transport (dds/impaired_transport.hpp) and the batch lab's simulated medium
/// (comm/medium.hpp) draw their decisions here.

#include <cstdint>
#include <random>

namespace mrnav::comm {

/// Deterministic, well-spread combination of a seed and a salt (SplitMix64 finaliser), so that
/// links sharing one seed (one per robot, salt = robot id) get independent streams.
[[nodiscard]] std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t salt);

/// What happens to one outgoing message (all its receivers share the fate).
struct LinkDecision {
  bool drop{false};
  double delay_s{0.0};  ///< meaningful when !drop
};

/// Seeded source of LinkDecisions; not thread-safe. Uses its own uniform-to-distribution
/// transforms so that a seed gives the same decisions with every standard library.
class LinkImpairment {
 public:
  /// `drop_probability` kappa in [0, 1], `delay_mean_s` delta >= 0 [s] (0 = no delay); throws
  /// std::invalid_argument outside these ranges or for non-finite values.
  LinkImpairment(double drop_probability, double delay_mean_s, std::uint64_t seed);
  /// Drop with probability kappa; otherwise a delay ~ Exp(mean delta) (0 when delta = 0).
  [[nodiscard]] LinkDecision next();
  [[nodiscard]] double dropProbability() const { return drop_probability_; }
  [[nodiscard]] double delayMean() const { return delay_mean_s_; }

 private:
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  double drop_probability_;
  double delay_mean_s_;
  std::mt19937_64 rng_;
};

}  // namespace mrnav::comm
