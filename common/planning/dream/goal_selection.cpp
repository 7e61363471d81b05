#include "planning/dream/goal_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mrnav::planning::dream {
namespace {

bool likelyObstacleAt(const geometry::AlignedBox& shape, const map::ObstacleMap* obstacles,
                      const Vector3& x, double p_min, std::vector<map::ObstacleBox>& scratch) {
  if (obstacles == nullptr) {
    return false;
  }
  scratch.clear();
  obstacles->boxesIntersecting(shape.translated(x), scratch);
  return std::any_of(scratch.begin(), scratch.end(), [p_min](const map::ObstacleBox& o) {
    return o.existence_probability >= p_min;
  });
}

}  // namespace

GoalSelection selectGoal(const splines::PiecewiseBezier& desired, const geometry::AlignedBox& shape,
                         const map::ObstacleMap* obstacles, const Vector3& position, double tau,
                         double p_min, double step, std::vector<map::ObstacleBox>& scratch) {
  if (desired.empty()) {
    throw std::invalid_argument("dream::selectGoal: empty desired trajectory");
  }
  if (!(step > 0.0) || !std::isfinite(step)) {
    throw std::invalid_argument("dream::selectGoal: step must be finite and > 0");
  }
  const double end = desired.duration();
  const auto samples = static_cast<long long>(std::ceil(end / step));
  GoalSelection result;
  double best = std::numeric_limits<double>::infinity();
  for (long long i = 0; i <= samples; ++i) {
    const double t = std::min(end, static_cast<double>(i) * step);
    const double d = (desired.eval(t) - position).squaredNorm();
    if (d < best) {
      best = d;
      result.closest_time = t;
    }
  }
  const double from = std::min(result.closest_time + tau, end);
  for (long long i = 0;; ++i) {
    const double t = std::min(end, from + static_cast<double>(i) * step);
    const Vector3 x = desired.eval(t);
    if (!likelyObstacleAt(shape, obstacles, x, p_min, scratch)) {
      result.goal = x;
      result.goal_time = t;
      return result;
    }
    if (t >= end) {
      break;
    }
  }
  result.goal = desired.eval(end);
  result.goal_time = end;
  result.free = false;
  return result;
}

}  // namespace mrnav::planning::dream
