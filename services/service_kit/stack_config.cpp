#include "service_kit/stack_config.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace mrnav::service_kit {

void WorldStackConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(step_s > 0.0, core::joinPath(path, "step_s"), "> 0", step_s);
  out.require(real_time_factor > 0.0 || (real_time_factor == 0.0 && lock_step),
              core::joinPath(path, "real_time_factor"), "> 0 (0 only with lock_step)", real_time_factor);
  out.require(!lock_step || dynamics == sim::DynamicsKind::kRigidBody, core::joinPath(path, "lock_step"),
              "only with dynamics rigid_body", lock_step);
  out.require(lock_step_timeout_s > 0.0, core::joinPath(path, "lock_step_timeout_s"), "> 0", lock_step_timeout_s);
  out.require(dynamics != sim::DynamicsKind::kRigidBody || step_s >= rigid_body.step_s - 1e-12,
              core::joinPath(path, "step_s"), ">= rigid_body.step_s", step_s);
  out.require(odometry_period_s >= step_s, core::joinPath(path, "odometry_period_s"), ">= step_s",
              odometry_period_s);
  out.require(start_timeout_s > 0.0, core::joinPath(path, "start_timeout_s"), "> 0", start_timeout_s);
  out.require(trajectory_topic == "reference" || trajectory_topic == "active",
              core::joinPath(path, "trajectory_topic"), "reference or active", trajectory_topic);
  out.require(end_linger_s >= 0.0, core::joinPath(path, "end_linger_s"), ">= 0", end_linger_s);
  out.require(checkpoint_period_s >= odometry_period_s && std::isfinite(checkpoint_period_s),
              core::joinPath(path, "checkpoint_period_s"), ">= odometry_period_s", checkpoint_period_s);
}

sim::DynamicsSetup WorldStackConfig::dynamicsSetup() const {
  return sim::DynamicsSetup{dynamics, rigid_body, dynamic_obstacles};
}

void PlannerStackConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(planning_lag_s >= 0.0, core::joinPath(path, "planning_lag_s"), ">= 0", planning_lag_s);
  out.require(projection_tolerance_m > 0.0, core::joinPath(path, "projection_tolerance_m"), "> 0",
              projection_tolerance_m);
  out.require(teammate_timeout_s > 0.0, core::joinPath(path, "teammate_timeout_s"), "> 0",
              teammate_timeout_s);
  out.require(prediction_timeout_s > 0.0, core::joinPath(path, "prediction_timeout_s"), "> 0",
              prediction_timeout_s);
}

void ControllerStackConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(reference == "reference" || reference == "active" || reference == "desired",
              core::joinPath(path, "reference"), "reference, active or desired", reference);
  out.require(neighbour_timeout_s > 0.0, core::joinPath(path, "neighbour_timeout_s"), "> 0", neighbour_timeout_s);
}

void RestartPolicy::validate(core::Violations& out, const std::string& path) const {
  out.require(policy == "never" || policy == "on_failure" || policy == "always", core::joinPath(path, "policy"),
              "never, on_failure or always", policy);
  out.require(max_restarts >= 0, core::joinPath(path, "max_restarts"), ">= 0", max_restarts);
  out.require(backoff_s >= 0.0 && std::isfinite(backoff_s), core::joinPath(path, "backoff_s"), ">= 0 and finite",
              backoff_s);
}

void PredictorStackConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(std::isfinite(sensing_period_s) && sensing_period_s >= 0.001 && sensing_period_s <= 10.0,
              core::joinPath(path, "sensing_period_s"), "in [0.001, 10]", sensing_period_s);
}

std::vector<std::string> robotModules(const StackScenario& config) {
  std::vector<std::string> modules;
  // Behaviour predictions only where there are dynamic obstacles to predict (Sec. 6.4.1.2).
  if (config.stack.world.dynamic_obstacles.count > 0) {
    modules.push_back("behavior_predictor");
  }
  // The kinematic world follows the planner's trajectories itself: no controller.
  if (config.stack.world.dynamics != sim::DynamicsKind::kRigidBody) {
    modules.push_back("medium_horizon_planner");
  } else if (config.stack.controller.reference == "desired") {
    modules.push_back("safe_controller");
  } else {
    modules.push_back("medium_horizon_planner");
    modules.push_back("safe_controller");
  }
  return modules;
}

StackScenario loadStackScenario(const std::string& file) {
  StackScenario result;
  result.file = file;
  std::vector<std::string> violations;
  try {
    result.scenario = scenario::loadScenarioFile(file, {"stack"});
  } catch (const core::ConfigError& e) {
    violations.insert(violations.end(), e.violations().begin(), e.violations().end());
  }
  const auto section = result.scenario.extensions.find("stack");
  if (section != result.scenario.extensions.end()) {
    try {
      result.stack = core::loadConfig<StackConfig>(section->second, "stack");
    } catch (const core::ConfigError& e) {
      for (const std::string& v : e.violations()) {
        violations.push_back(file + ": " + v);
      }
    }
  }
  const std::size_t vehicles = result.stack.world.rigid_body.vehicles.size();
  if (violations.empty() && vehicles != 0 && vehicles != result.scenario.robotCount()) {
    violations.push_back(file + ": stack.world.rigid_body.vehicles: must have one entry per robot (" +
                         std::to_string(result.scenario.robotCount()) + "), got " + std::to_string(vehicles));
  }
  if (!violations.empty()) {
    throw core::ConfigError(violations);
  }
  return result;
}

}  // namespace mrnav::service_kit
