#pragma once
/// Portable sampling helpers for the map library's seeded operations (internal).
///
/// std::uniform_real_distribution and friends are implementation-defined, so maps generated
/// with them could differ between standard libraries; these helpers depend only on the raw
/// std::mt19937_64 sequence, which the standard fixes.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>

namespace mrnav::map::detail {

/// Uniform double in [0, 1) built from the top 53 bits of one draw.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

/// Uniform integer in [0, n) by rejection (unbiased); precondition n > 0.
inline std::size_t uniformIndex(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t draw = rng();
  while (draw >= limit) {
    draw = rng();
  }
  return static_cast<std::size_t>(draw % range);
}

}  // namespace mrnav::map::detail
