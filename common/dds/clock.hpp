#pragma once
/// Time sources (architecture.md, "Time"): wall time, or simulation time driven by the world's
/// clock topic (sim_clock.hpp). All times are seconds since the clock's epoch.

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "dds/samples.hpp"

namespace mrnav::dds {

/// Identity type; implementations are thread-safe.
class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  /// Current time [s].
  [[nodiscard]] virtual double now() = 0;
  [[nodiscard]] virtual TimeSource source() const = 0;
  /// Blocks until now() >= t_s or `max_wait` of wall time elapsed; true when t_s was reached.
  virtual bool waitUntil(double t_s, std::chrono::nanoseconds max_wait) = 0;
};

/// POSIX wall time (std::chrono::system_clock).
class WallClock final : public Clock {
 public:
  [[nodiscard]] double now() override;
  [[nodiscard]] TimeSource source() const override { return TimeSource::kWall; }
  bool waitUntil(double t_s, std::chrono::nanoseconds max_wait) override;
};

/// Time set by hand (tests, the batch lab); starts at `start_s`.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(double start_s = 0.0, TimeSource source = TimeSource::kSim)
      : now_s_(start_s), source_(source) {}
  [[nodiscard]] double now() override;
  [[nodiscard]] TimeSource source() const override { return source_; }
  bool waitUntil(double t_s, std::chrono::nanoseconds max_wait) override;
  /// Moves time to max(now, t_s) (time never runs backwards) and wakes waiters.
  void set(double t_s);
  /// Moves time forward by dt_s >= 0.
  void advance(double dt_s);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  double now_s_;
  TimeSource source_;
};

}  // namespace mrnav::dds
