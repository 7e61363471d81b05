#include "planning/stall_detector.hpp"

#include <algorithm>

namespace mrnav::planning {

bool StallDetector::update(double time, const Vector3& position, const Vector3& goal) {
  if (!recent_.empty() && time < recent_.back().first) {
    recent_.clear();  // time went back: a new run
  }
  recent_.emplace_back(time, position);
  // Keep the newest sample at least `window` old, so the front tells whether the history
  // covers the window.
  while (recent_.size() >= 2 && recent_[1].first <= time - window_) {
    recent_.pop_front();
  }
  if (recent_.front().first > time - window_) {
    return false;
  }
  if ((goal - position).norm() <= distance_) {
    return false;
  }
  return std::all_of(recent_.begin(), recent_.end(), [&](const auto& sample) {
    return (sample.second - position).norm() <= distance_;
  });
}

}  // namespace mrnav::planning
