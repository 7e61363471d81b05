#include "dynamics/robot_motion.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace mrnav::sim {
namespace {
constexpr double kTimeEpsilon = 1e-9;
}  // namespace

RobotMotion::RobotMotion(const Vector3& hold, std::optional<planning::TimedTrajectory> active,
                         std::vector<planning::TimedTrajectory> pending)
    : hold_(hold), active_(std::move(active)), pending_(std::move(pending)) {
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const planning::TimedTrajectory& a, const planning::TimedTrajectory& b) {
                     return a.activation_s < b.activation_s;
                   });
}

void RobotMotion::enqueue(planning::TimedTrajectory trajectory) {
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const planning::TimedTrajectory& p) {
                                  return p.activation_s >= trajectory.activation_s - kTimeEpsilon;
                                }),
                 pending_.end());
  pending_.push_back(std::move(trajectory));
  std::sort(pending_.begin(), pending_.end(),
            [](const planning::TimedTrajectory& a, const planning::TimedTrajectory& b) {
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
  return planning::playback(*active_, t, k);
}

double RobotMotion::speedBound(double until) const {
  double bound = speedBound();
  for (const planning::TimedTrajectory& p : pending_) {
    if (p.activation_s <= until + kTimeEpsilon) {
      bound = std::max(bound, p.speed_bound);
    }
  }
  return bound;
}

}  // namespace mrnav::sim
