#include "planning/plan_history.hpp"

#include <algorithm>
#include <utility>

namespace mrnav::planning {
namespace {

constexpr double kTimeEpsilon = 1e-9;

ProjectedState along(const TimedTrajectory& timed, double t, int continuity) {
  ProjectedState p;
  p.projection = Projection::kOpenLoop;
  for (int k = 0; k <= continuity; ++k) {
    p.state.push_back(playback(timed, t, k));
  }
  p.previous = timed.trajectory.tail(std::max(0.0, t - timed.activation_s));
  return p;
}

}  // namespace

const char* toString(Projection p) {
  switch (p) {
    case Projection::kOpenLoop:
      return "open_loop";
    case Projection::kClosedLoop:
      return "closed_loop";
  }
  return "?";
}

void PlanHistory::add(TimedTrajectory trajectory) {
  plans_.push_back(std::move(trajectory));
  while (plans_.size() > capacity_) {
    plans_.pop_front();
  }
}

const TimedTrajectory* PlanHistory::inEffect(double t) const {
  const TimedTrajectory* found = nullptr;
  for (const TimedTrajectory& p : plans_) {
    if (p.activation_s <= t + kTimeEpsilon) {
      found = &p;
    }
  }
  return found;
}

ProjectedState PlanHistory::project(const MeasuredState& odometry, double activation_s, int continuity,
                                    double tolerance_m) {
  const double stamp = odometry.stamp_s;
  auto matches = [&](const TimedTrajectory& p) {
    return (playback(p, stamp, 0) - odometry.position).norm() <= tolerance_m;
  };
  const TimedTrajectory* expected = inEffect(stamp);
  const bool consistent = !plans_.empty() && (expected == nullptr || matches(*expected));
  if (consistent) {
    const TimedTrajectory* next = inEffect(activation_s);
    if (next != nullptr) {
      return along(*next, activation_s, continuity);
    }
  } else {
    for (auto it = plans_.rbegin(); it != plans_.rend(); ++it) {
      if (it->activation_s <= stamp + kTimeEpsilon && matches(*it)) {
        plans_.erase(it.base(), plans_.end());
        return along(plans_.back(), activation_s, continuity);
      }
    }
    plans_.clear();
  }
  ProjectedState p;
  p.projection = Projection::kClosedLoop;
  const double ahead = std::max(0.0, activation_s - stamp);
  p.state.assign(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
  p.state[0] = odometry.position + odometry.velocity * ahead;
  if (continuity >= 1) {
    p.state[1] = odometry.velocity;
  }
  return p;
}

}  // namespace mrnav::planning
