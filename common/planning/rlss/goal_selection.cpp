#include "planning/rlss/goal_selection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mrnav::planning::rlss {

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
  const double target = input.time + config.planning_horizon;
  const double first = std::clamp(target, 0.0, horizon_end);
  const double step = config.goal_search_time_step;
  GoalSelectionResult result;

  const auto test = [&](double t) {
    ++result.evaluations;
    const Vector3 x = input.desired->eval(t);
    if (clearOfObjects(input, x, config.safety_distance, scratch)) {
      result.goal = x;
      result.goal_time = t;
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
  result.on_desired = false;
  return result;
}

}  // namespace mrnav::planning::rlss
