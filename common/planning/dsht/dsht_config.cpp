#include "planning/dsht/dsht_config.hpp"

#include <cmath>

namespace mrnav::planning::dsht {

void DshtConfig::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  const bool rate_ok = std::isfinite(detection_rate) && detection_rate > 0.0 &&
                       detection_rate <= 1000.0;
  out.require(rate_ok, joinPath(path, "detection_rate"), "in (0, 1000]", detection_rate);
  out.require(capacity_per_teammate >= 2 && capacity_per_teammate <= 1000000,
              joinPath(path, "capacity_per_teammate"), "in [2, 1000000]", capacity_per_teammate);
  const bool bound_ok = std::isfinite(max_success_interval) && max_success_interval >= 0.0 &&
                        max_success_interval <= 1e6;
  out.require(bound_ok, joinPath(path, "max_success_interval"), "0 (none) or in (0, 1e6]",
              max_success_interval);
  if (rate_ok && bound_ok && max_success_interval > 0.0) {
    // With U, T_ij >= floor((T~ - U) rate) keeps at most ceil(U rate) + 2 frames: the capacity
    // must never bind, or a reset would make the robot hold past U (docs/dsht.md).
    const double needed = std::ceil(max_success_interval * detection_rate) + 2.0;
    out.require(static_cast<double>(capacity_per_teammate) >= needed,
                joinPath(path, "capacity_per_teammate"),
                ">= ceil(max_success_interval * detection_rate) + 2 = " +
                    std::to_string(static_cast<long long>(needed)) + " when U is set",
                capacity_per_teammate);
  }
}

}  // namespace mrnav::planning::dsht
