#pragma once
/// The stall test the planners share (not in the text): a robot is stalled when every position
/// of the last `window` seconds of calls lies within `distance` of its current one while it is
/// farther than `distance` from its goal. RLSS uses it for its stall path hysteresis
/// (docs/rlss.md "Path hysteresis"), AsyncBVC for its stall climb (docs/ebvc.md "Stall
/// climb").

#include "core/types.hpp"

#include <deque>
#include <utility>

namespace mrnav::planning {

class StallDetector {
 public:
  /// window [s] > 0, distance [m] > 0 (validated by the owning planner's config).
  StallDetector(double window, double distance) : window_(window), distance_(distance) {}

  /// Records the call at `time` [s] with the robot at `position` and returns whether the robot
  /// is stalled short of `goal`. A time earlier than the last call's starts a new history (a
  /// new run). Not stalled until the history covers the whole window.
  bool update(double time, const Vector3& position, const Vector3& goal);

 private:
  double window_;
  double distance_;
  /// (time, position) of the calls of the last window seconds; the front is the newest sample
  /// at least `window` old.
  std::deque<std::pair<double, Vector3>> recent_;
};

}  // namespace mrnav::planning
