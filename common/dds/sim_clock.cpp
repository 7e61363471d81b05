#include "dds/sim_clock.hpp"

#include <algorithm>

namespace mrnav::dds {

SimClock::SimClock(const Participant& participant, const std::string& topic,
                   const std::string& profile)
    : reader_(participant, topic, profile) {}

void SimClock::drainLocked() {
  for (const ClockSample& tick : reader_.take()) {
    if (!synchronized_ || tick.header.stamp_s > now_s_) {
      now_s_ = tick.header.stamp_s;
      real_time_factor_ = tick.real_time_factor;
    }
    synchronized_ = true;
  }
}

double SimClock::now() {
  std::lock_guard<std::mutex> lock(mutex_);
  drainLocked();
  return now_s_;
}

bool SimClock::waitUntil(double t_s, std::chrono::nanoseconds max_wait) {
  const auto deadline = std::chrono::steady_clock::now() + max_wait;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drainLocked();
      if (synchronized_ && now_s_ >= t_s) {
        return true;
      }
    }
    const auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::steady_clock::duration::zero()) {
      return false;
    }
    reader_.waitForData(std::chrono::duration_cast<std::chrono::nanoseconds>(remaining));
  }
}

bool SimClock::synchronized() {
  std::lock_guard<std::mutex> lock(mutex_);
  drainLocked();
  return synchronized_;
}

double SimClock::realTimeFactor() {
  std::lock_guard<std::mutex> lock(mutex_);
  drainLocked();
  return real_time_factor_;
}

ReaderStatistics SimClock::statistics() {
  std::lock_guard<std::mutex> lock(mutex_);
  return reader_.statistics();
}

}  // namespace mrnav::dds
