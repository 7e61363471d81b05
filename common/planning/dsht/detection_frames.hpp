#pragma once
/// Detection frames from a stream of shape publications: the bridge between sensed teammate
/// shapes that arrive one sample at a time (the stack's teammate topic) and the per-frame input of
/// HyperplaneTrajectories (Sec. 5.6.2: every robot samples its teammates at the same instants of a
/// shared detection clock). Reference: docs/deploy.md "DSHT in the stack".

#include <cstdint>
#include <map>
#include <vector>

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "planning/dsht/hyperplane_trajectories.hpp"
#include "planning/planner.hpp"

namespace mrnav::planning::dsht {

/// Groups shape samples by publication stamp into detection frames and hands complete frames
/// to a HyperplaneTrajectories. Shapes are published at `publication_rate`; every k-th
/// publication, k = max(1, round(publication_rate / wanted_rate)), is a detection frame, the
/// same publications for every robot, so both robots of a pair compute their plane from the same
/// samples. A frame is complete once a sample of a later frame has arrived; a teammate missing
/// from a complete frame is a gap that HyperplaneTrajectories handles (reset and hold). Not
/// thread-safe. Throws std::invalid_argument for non-positive or non-finite rates.
class DetectionFrames {
 public:
  DetectionFrames(RobotId self, double publication_rate, double wanted_rate);

  /// The detection rate the frames have, publication_rate / k [Hz].
  [[nodiscard]] double rate() const { return publication_rate_ / double(stride_); }
  /// Publications per frame, k >= 1.
  [[nodiscard]] std::int64_t stride() const { return stride_; }

  /// Adds robot `robot`'s position and world-frame shape `occupied` (the ego robot's too: its
  /// own shape at the frame) published at `stamp_s`; stamps off the frame clock or of frames
  /// already fed are ignored.
  void add(double stamp_s, RobotId robot, const Vector3& position, const geometry::AlignedBox& occupied);

  /// Feeds every complete frame that holds the ego robot's own shape to `book` (addFrame), oldest
  /// first, and forgets it; returns how many frames were fed.
  int feed(HyperplaneTrajectories& book);

 private:
  RobotId self_;
  double publication_rate_;
  std::int64_t stride_;
  std::map<std::int64_t, std::vector<SensedRobot>> frames_;
  std::int64_t last_fed_{-1};
};

}  // namespace mrnav::planning::dsht
