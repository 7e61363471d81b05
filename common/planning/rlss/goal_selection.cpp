#include "planning/rlss/goal_selection.hpp"

#include "collision/intersection.hpp"
#include "planning/rlss/collision_queries.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace mrnav::planning::rlss {

namespace {
/// Longest piece of a sight segment queried at once [m].
constexpr double kSightChunk = 1.0;
}  // namespace

using geometry::AlignedBox;

bool clearOfObjects(const GoalSelectionInput& input, const Vector3& x, double distance,
                    std::vector<map::ObstacleBox>& scratch) {
  const AlignedBox body = input.shape.translated(x);
  // Inside W with every face at least `distance` away (min-dist to the boundary of W). Along an
  // axis where W is no thicker than the robot (a planar robot, docs/design-decisions.md) the
  // faces are not obstacles and only containment is required.
  const Vector3 low_gap = body.min() - input.workspace.min();
  const Vector3 high_gap = input.workspace.max() - body.max();
  for (int a = 0; a < 3; ++a) {
    const bool thin = input.workspace.size()[a] - input.shape.size()[a] <= kThinAxis;
    const double required = thin ? -kThinAxis : distance;
    if (low_gap[a] < required || high_gap[a] < required) {
      return false;
    }
  }
  if (input.robots != nullptr) {
    for (const AlignedBox& r : *input.robots) {
      if (body.distance(r) < distance || (distance == 0.0 && body.intersects(r))) {
        return false;
      }
    }
  }
  if (input.obstacles != nullptr) {
    scratch.clear();
    input.obstacles->boxesIntersecting(body.inflated(distance), scratch);
    for (const map::ObstacleBox& o : scratch) {
      if (body.distance(o.box) < distance || (distance == 0.0 && body.intersects(o.box))) {
        return false;
      }
    }
  }
  return true;
}

GoalSelectionResult selectGoal(const GoalSelectionInput& input, const RlssConfig& config,
                               std::vector<map::ObstacleBox>& scratch) {
  if (input.desired == nullptr || input.desired->empty()) {
    throw std::invalid_argument("selectGoal: desired trajectory must be set and non-empty");
  }
  const double horizon_end = input.desired->duration();
  const double origin =
      input.progress_time ? std::min(*input.progress_time, input.time) : input.time;
  const double target = origin + config.planning_horizon;
  const double first = std::clamp(target, 0.0, horizon_end);
  const double step = config.goal_search_time_step;
  GoalSelectionResult result;

  const auto test = [&](double t) {
    ++result.evaluations;
    const Vector3 x = input.desired->eval(t);
    if (clearOfObjects(input, x, config.safety_distance, scratch)) {
      result.goal = x;
      result.goal_time = t;
      result.reach_time = input.time + (t - origin);
      result.on_desired = true;
      return true;
    }
    return false;
  };

  if (test(first)) {
    return result;
  }
  // Candidates first + k step (later) and first - k step (earlier), in order of |t - target|;
  // the interval ends are tested exactly once when a step passes them.
  bool up_open = first < horizon_end;
  bool down_open = first > 0.0;
  for (long k = 1; up_open || down_open; ++k) {
    const double offset = static_cast<double>(k) * step;
    if (up_open) {
      double t = first + offset;
      if (t >= horizon_end) {
        t = horizon_end;
        up_open = false;
      }
      if (test(t)) {
        return result;
      }
    }
    if (down_open) {
      double t = first - offset;
      if (t <= 0.0) {
        t = 0.0;
        down_open = false;
      }
      if (test(t)) {
        return result;
      }
    }
  }
  result.goal = input.position;
  result.goal_time = input.time;
  result.reach_time = input.time;
  result.on_desired = false;
  return result;
}

bool inSight(const map::ObstacleMap* obstacles, const Vector3& a, const Vector3& b,
             std::vector<map::ObstacleBox>& scratch) {
  if (obstacles == nullptr) {
    return true;
  }
  const double length = (b - a).norm();
  const int chunks = std::max(1, static_cast<int>(std::ceil(length / kSightChunk)));
  for (int c = 0; c < chunks; ++c) {
    const Vector3 from = a + (b - a) * (static_cast<double>(c) / chunks);
    const Vector3 to = a + (b - a) * (static_cast<double>(c + 1) / chunks);
    scratch.clear();
    obstacles->boxesIntersecting(AlignedBox(from.cwiseMin(to), from.cwiseMax(to)), scratch);
    for (const map::ObstacleBox& o : scratch) {
      if (collision::segmentIntersectsBox(from, to, o.box.min(), o.box.max())) {
        return false;
      }
    }
  }
  return true;
}

double trackProgress(const splines::PiecewiseBezier& desired, double from, double window,
                     double step, const Vector3& p, const map::ObstacleMap* obstacles,
                     std::vector<map::ObstacleBox>& scratch) {
  if (desired.empty()) {
    throw std::invalid_argument("trackProgress: desired trajectory must be non-empty");
  }
  if (!(step > 0.0)) {
    throw std::invalid_argument("trackProgress: step must be > 0");
  }
  const double end = desired.duration();
  const double first = std::clamp(from, 0.0, end);
  const double last = std::clamp(from + std::max(window, 0.0), first, end);
  const auto sampleTime = [&](long k) {
    return std::min(first + static_cast<double>(k) * step, last);
  };
  // Common case without allocation: the closest sample (the earliest on ties) is in sight.
  double closest_time = first;
  double closest = std::numeric_limits<double>::infinity();
  for (long k = 0;; ++k) {
    const double t = sampleTime(k);
    const double d = (desired.eval(t) - p).squaredNorm();
    if (d < closest) {
      closest = d;
      closest_time = t;
    }
    if (t >= last) {
      break;
    }
  }
  if (inSight(obstacles, p, desired.eval(closest_time), scratch)) {
    return closest_time;
  }
  // Otherwise closest first over all samples (stable: the earliest wins ties); a hidden sample
  // rules out its neighbours within kProgressSightSpacing, so at most (window / spacing + 1)
  // sight tests run.
  std::vector<std::pair<double, double>> candidates;
  for (long k = 0;; ++k) {
    const double t = sampleTime(k);
    candidates.emplace_back((desired.eval(t) - p).squaredNorm(), t);
    if (t >= last) {
      break;
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> hidden{closest_time};
  for (const auto& [distance, t] : candidates) {
    (void)distance;
    if (std::any_of(hidden.begin(), hidden.end(),
                    [t = t](double h) { return std::abs(t - h) < kProgressSightSpacing; })) {
      continue;
    }
    if (inSight(obstacles, p, desired.eval(t), scratch)) {
      return t;
    }
    hidden.push_back(t);
  }
  return first;
}

bool desiredStretchFree(const splines::PiecewiseBezier& desired, double from, double to,
                        const map::ObstacleMap* obstacles, std::vector<map::ObstacleBox>& scratch) {
  if (desired.empty()) {
    throw std::invalid_argument("desiredStretchFree: desired trajectory must be non-empty");
  }
  const double end = desired.duration();
  const double first = std::clamp(std::min(from, to), 0.0, end);
  const double last = std::clamp(std::max(from, to), 0.0, end);
  Vector3 previous = desired.eval(first);
  for (long k = 1;; ++k) {
    const double t = std::min(first + static_cast<double>(k) * kProgressSightSpacing, last);
    const Vector3 next = desired.eval(t);
    if (!inSight(obstacles, previous, next, scratch)) {
      return false;
    }
    if (t >= last) {
      return true;
    }
    previous = next;
  }
}

}  // namespace mrnav::planning::rlss
