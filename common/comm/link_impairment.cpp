#include "comm/link_impairment.hpp"

#include <cmath>
#include <stdexcept>

namespace mrnav::comm {

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

LinkImpairment::LinkImpairment(double drop_probability, double delay_mean_s, std::uint64_t seed)
    : drop_probability_(drop_probability), delay_mean_s_(delay_mean_s), rng_(seed) {
  if (!(drop_probability >= 0.0 && drop_probability <= 1.0)) {
    throw std::invalid_argument("LinkImpairment: drop probability must be in [0, 1]");
  }
  if (!(delay_mean_s >= 0.0) || !std::isfinite(delay_mean_s)) {
    throw std::invalid_argument("LinkImpairment: mean delay must be finite and >= 0");
  }
}

double LinkImpairment::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

LinkDecision LinkImpairment::next() {
  LinkDecision d;
  if (drop_probability_ > 0.0 && uniform() < drop_probability_) {
    d.drop = true;
    return d;
  }
  if (delay_mean_s_ > 0.0) {
    // Inverse CDF of Exp(1/delta); 1 - u is in (0, 1], so the log is finite.
    d.delay_s = -delay_mean_s_ * std::log1p(-uniform());
  }
  return d;
}

}  // namespace mrnav::comm
