#pragma once
/// Process logging (conventions, "Logging"): spdlog to stderr with the process and robot in every
/// line, and a rate limiter for anything logged from inside a loop.

#include "core/types.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace mrnav::service_kit {

/// Configures the default spdlog logger: stderr, pattern with `process` (and `robot`), `level`
/// one of trace|debug|info|warn|error (throws UsageError otherwise).
void setupLogging(const std::string& process, const std::optional<RobotId>& robot,
                  const std::string& level);

/// Lets one event through per interval and counts the ones it held back. Not thread-safe.
class RateLimiter {
 public:
  /// At most one allowed event per `interval`.
  explicit RateLimiter(std::chrono::steady_clock::duration interval = std::chrono::seconds(5))
      : interval_(interval) {}
  /// True when the caller may log now; otherwise counts a suppressed event.
  bool allow();
  /// Events held back between the previous allowed one and the latest allowed one.
  [[nodiscard]] std::uint64_t heldBack() const { return held_back_; }

 private:
  std::chrono::steady_clock::duration interval_;
  std::optional<std::chrono::steady_clock::time_point> last_;
  std::uint64_t suppressed_{0};
  std::uint64_t held_back_{0};
};

}  // namespace mrnav::service_kit
