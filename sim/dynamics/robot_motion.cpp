#include "dynamics/robot_motion.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace mrnav::sim {
namespace {
constexpr double kTimeEpsilon = 1e-9;
}  // namespace

void RobotMotion::enqueue(splines::TimedTrajectory trajectory) {
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const splines::TimedTrajectory& p) {
                                  return p.activation_s >= trajectory.activation_s - kTimeEpsilon;
                                }),
                 pending_.end());
  pending_.push_back(std::move(trajectory));
  std::sort(pending_.begin(), pending_.end(),
            [](const splines::TimedTrajectory& a, const splines::TimedTrajectory& b) {
              return a.activation_s < b.activation_s;
            });
}

bool RobotMotion::activate(double t) {
  auto due = pending_.end();
  for (auto it = pending_.begin(); it != pending_.end() && it->activation_s <= t + kTimeEpsilon; ++it) {
    due = it;
  }
  if (due == pending_.end()) {
    return false;
  }
  active_ = std::move(*due);
  pending_.erase(pending_.begin(), std::next(due));
  return true;
}

Vector3 RobotMotion::derivative(double t, int k) const {
  if (!active_) {
    return k == 0 ? hold_ : Vector3::Zero();
  }
  return splines::playback(*active_, t, k);
}

double RobotMotion::speedBound(double until) const {
  double bound = speedBound();
  for (const splines::TimedTrajectory& p : pending_) {
    if (p.activation_s <= until + kTimeEpsilon) {
      bound = std::max(bound, p.speed_bound);
    }
  }
  return bound;
}

}  // namespace mrnav::sim
