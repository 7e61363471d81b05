#include "scenario/planner_setup.hpp"

#include <vector>

#include "core/config.hpp"

namespace mrnav::scenario {

planning::PlannerContext plannerContext(const Scenario& scenario) {
  planning::PlannerContext context;
  context.replanning_period = scenario.replanning_period;
  return context;
}

std::shared_ptr<const planning::LoadedPlanner> loadPlanner(const Scenario& scenario,
                                                           const std::string& name) {
  const planning::PlannerEntry& entry = planning::plannerEntry(name);
  return entry.load(scenario.planner.params(name), "planner." + name, plannerContext(scenario));
}

void validatePlannerSections(const Scenario& scenario) {
  std::vector<std::string> problems;
  for (const std::string& name : planning::plannerNames()) {
    const YAML::Node given = scenario.planner.params(name);
    const bool present = given.IsDefined() && !given.IsNull();
    if (!present && name != scenario.planner.name) {
      continue;
    }
    try {
      (void)loadPlanner(scenario, name);
    } catch (const core::ConfigError& e) {
      problems.insert(problems.end(), e.violations().begin(), e.violations().end());
    }
  }
  if (!problems.empty()) {
    throw core::ConfigError(problems);
  }
}

YAML::Node describePlannerConfig(const Scenario& scenario, const std::string& name) {
  return loadPlanner(scenario, name)->describe();
}

PlannerFactory plannerFactory(const Scenario& scenario) {
  const std::shared_ptr<const planning::LoadedPlanner> loaded =
      loadPlanner(scenario, scenario.planner.name);
  return [loaded](const planning::RobotTask& task) { return loaded->create(task); };
}

}  // namespace mrnav::scenario
