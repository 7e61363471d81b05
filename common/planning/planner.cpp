#include "planning/planner.hpp"

#include <stdexcept>

namespace mrnav::planning {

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
  if (snapshot.state.size() != static_cast<std::size_t>(task_.continuity) + 1) {
    result.status = PlanStatus::kInvalidInput;
    result.message = "snapshot.state must hold continuity + 1 = " +
                     std::to_string(task_.continuity + 1) + " derivatives, got " +
                     std::to_string(snapshot.state.size());
    result.total_seconds = watch.elapsedS();
    return result;
  }
  for (const auto& v : snapshot.state) {
    if (!v.allFinite()) {
      result.status = PlanStatus::kInvalidInput;
      result.message = "snapshot.state holds a non-finite value";
      result.total_seconds = watch.elapsedS();
      return result;
    }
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
