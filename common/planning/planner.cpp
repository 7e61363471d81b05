#include "planning/planner.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace mrnav::planning {
namespace {

bool finiteBox(const geometry::AlignedBox& box) {
  return box.min().allFinite() && box.max().allFinite();
}

/// Why the snapshot is malformed, or nothing when it is well formed.
std::optional<std::string> snapshotProblem(const Snapshot& snapshot, int continuity) {
  if (snapshot.state.size() != static_cast<std::size_t>(continuity) + 1) {
    return "snapshot.state must hold continuity + 1 = " + std::to_string(continuity + 1) +
           " derivatives, got " + std::to_string(snapshot.state.size());
  }
  for (const auto& v : snapshot.state) {
    if (!v.allFinite()) {
      return std::string("snapshot.state holds a non-finite value");
    }
  }
  if (!std::isfinite(snapshot.time)) {
    return std::string("snapshot.time is not finite");
  }
  for (const SensedRobot& r : snapshot.robots) {
    if (!r.position.allFinite() || !finiteBox(r.shape)) {
      return "snapshot.robots: robot " + std::to_string(r.id.value) + " has a non-finite shape";
    }
  }
  for (const DynamicObstacle& o : snapshot.dynamic_obstacles) {
    const std::string which = "snapshot.dynamic_obstacles: obstacle " + std::to_string(o.id);
    if (!o.position.allFinite() || !o.velocity.allFinite() || !finiteBox(o.shape)) {
      return which + " has a non-finite shape or state";
    }
    double total = 0.0;
    for (const BehaviorHypothesis& b : o.behaviors) {
      if (!b.movement || !b.interaction) {
        return which + " has a behaviour without a movement or interaction model";
      }
      if (!(b.probability >= 0.0 && b.probability <= 1.0)) {
        return which + " has a behaviour probability outside [0, 1]";
      }
      total += b.probability;
    }
    if (total > 1.0 + 1e-9) {
      return which + "'s behaviour probabilities sum to more than 1 (Sec. 6.2)";
    }
  }
  return std::nullopt;
}

}  // namespace

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kSearchFailed:
      return "search_failed";
    case PlanStatus::kOptimizationFailed:
      return "optimization_failed";
    case PlanStatus::kDynamicsViolated:
      return "dynamics_violated";
    case PlanStatus::kTimeLimit:
      return "time_limit";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

Planner::Planner(RobotTask task) : task_(std::move(task)) {
  if (task_.continuity < 0) {
    throw std::invalid_argument("RobotTask.continuity must be >= 0");
  }
  for (double g : task_.max_derivative) {
    if (!(g > 0)) {
      throw std::invalid_argument("RobotTask.max_derivative entries must be > 0");
    }
  }
  if (task_.desired.empty()) {
    throw std::invalid_argument("RobotTask.desired must not be empty");
  }
}

PlanResult Planner::plan(const Snapshot& snapshot, const core::StopCondition& stop) {
  const core::Stopwatch watch;
  PlanResult result;
  if (std::optional<std::string> problem = snapshotProblem(snapshot, task_.continuity)) {
    result.status = PlanStatus::kInvalidInput;
    result.message = std::move(*problem);
    result.total_seconds = watch.elapsedS();
    return result;
  }
  result = doPlan(snapshot, stop);
  result.total_seconds = watch.elapsedS();
  if (result.ok() && result.trajectory.empty()) {
    result.status = PlanStatus::kOptimizationFailed;
    result.message = "postcondition: successful plan returned an empty trajectory";
  }
  if (result.ok()) {
    constexpr double kStartTolerance = 1e-5;
    for (int k = 0; k <= task_.continuity; ++k) {
      const Vector3 d = result.trajectory.derivative(0.0, k) - snapshot.state[static_cast<std::size_t>(k)];
      if (d.norm() > kStartTolerance * (1.0 + snapshot.state[static_cast<std::size_t>(k)].norm())) {
        result.status = PlanStatus::kOptimizationFailed;
        result.message = "postcondition: trajectory does not start at the current state (derivative " +
                         std::to_string(k) + ", error " + std::to_string(d.norm()) + ")";
        break;
      }
    }
  }
  return result;
}

}  // namespace mrnav::planning
