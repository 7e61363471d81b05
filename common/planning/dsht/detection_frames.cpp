#include "planning/dsht/detection_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mrnav::planning::dsht {

DetectionFrames::DetectionFrames(RobotId self, double publication_rate, double wanted_rate)
    : self_(self), publication_rate_(publication_rate), stride_(1) {
  if (!(std::isfinite(publication_rate) && publication_rate > 0.0 && std::isfinite(wanted_rate) &&
        wanted_rate > 0.0)) {
    throw std::invalid_argument("DetectionFrames: rates must be finite and > 0");
  }
  stride_ = std::max<std::int64_t>(1, std::llround(publication_rate / wanted_rate));
}

void DetectionFrames::add(double stamp_s, RobotId robot, const Vector3& position,
                          const geometry::AlignedBox& occupied) {
  if (!std::isfinite(stamp_s)) {
    return;
  }
  const std::int64_t publication = std::llround(stamp_s * publication_rate_);
  const std::int64_t frame = publication / stride_;
  if (publication % stride_ != 0 || frame <= last_fed_) {
    return;
  }
  SensedRobot r;
  r.id = robot;
  r.shape = occupied;
  r.position = position;
  frames_[frame].push_back(r);
}

int DetectionFrames::feed(HyperplaneTrajectories& book) {
  int fed = 0;
  const double frame_rate = rate();
  while (frames_.size() > 1) {
    auto it = frames_.begin();
    const std::vector<SensedRobot>& robots = it->second;
    const auto self = std::find_if(robots.begin(), robots.end(),
                                   [&](const SensedRobot& r) { return r.id == self_; });
    if (self != robots.end()) {
      (void)book.addFrame(double(it->first) / frame_rate, self->shape, robots);
      ++fed;
    }
    last_fed_ = it->first;
    frames_.erase(it);
  }
  return fed;
}

}  // namespace mrnav::planning::dsht
