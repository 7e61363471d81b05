#include "dds/clock.hpp"

#include <algorithm>
#include <thread>

namespace mrnav::dds {

double WallClock::now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool WallClock::waitUntil(double t_s, std::chrono::nanoseconds max_wait) {
  const double remaining_s = t_s - now();
  if (remaining_s <= 0.0) {
    return true;
  }
  const auto remaining = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(remaining_s));
  std::this_thread::sleep_for(std::min(remaining, max_wait));
  return now() >= t_s;
}

double ManualClock::now() {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_s_;
}

bool ManualClock::waitUntil(double t_s, std::chrono::nanoseconds max_wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, max_wait, [&] { return now_s_ >= t_s; });
}

void ManualClock::set(double t_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    now_s_ = std::max(now_s_, t_s);
  }
  cv_.notify_all();
}

void ManualClock::advance(double dt_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    now_s_ += std::max(0.0, dt_s);
  }
  cv_.notify_all();
}

}  // namespace mrnav::dds
