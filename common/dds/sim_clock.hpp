#pragma once
/// Simulation time from the world's clock topic (architecture.md, "Time").

#include <mutex>
#include <string>

#include "dds/clock.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"

namespace mrnav::dds {

/// Clock whose now() is the newest header stamp received on the clock topic (never decreasing,
/// so a re-ordered tick is ignored); 0 before the first tick. Thread-safe.
class SimClock final : public Clock {
 public:
  /// Throws ProfileError or DdsError.
  explicit SimClock(const Participant& participant, const std::string& topic = topics::kClock,
                    const std::string& profile = qos::kStateReader);
  [[nodiscard]] double now() override;
  [[nodiscard]] TimeSource source() const override { return TimeSource::kSim; }
  bool waitUntil(double t_s, std::chrono::nanoseconds max_wait) override;
  /// True once a tick has arrived.
  [[nodiscard]] bool synchronized();
  /// Latest measured real-time factor published by the world.
  [[nodiscard]] double realTimeFactor();
  [[nodiscard]] ReaderStatistics statistics();

 private:
  void drainLocked();
  std::mutex mutex_;
  Reader<msgs::Clock> reader_;
  double now_s_{0.0};
  double real_time_factor_{1.0};
  bool synchronized_{false};
};

}  // namespace mrnav::dds
