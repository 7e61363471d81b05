#pragma once
/// The scenario's planner, built through the planner registry (planning/registry.hpp): the
/// lab, `mrnav-experiment validate` and the planner service all create planners here.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>

#include "planning/planner.hpp"
#include "planning/registry.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::scenario {

/// Creates the planner of one robot; called once per robot per run.
using PlannerFactory =
    std::function<std::unique_ptr<planning::Planner>(const planning::RobotTask&)>;

/// What the scenario gives every planner besides its section (the replanning period).
[[nodiscard]] planning::PlannerContext plannerContext(const Scenario& scenario);

/// Loads planner `name`'s section of the scenario (defaults when absent) through its registry
/// entry; throws core::ConfigError naming `planner.<name>.<key>` for unknown keys or invalid
/// values, and on `planner.name` for an unknown planner.
[[nodiscard]] std::shared_ptr<const planning::LoadedPlanner> loadPlanner(const Scenario& scenario,
                                                                         const std::string& name);

/// Loads every planner section present in the scenario (and the chosen planner's, even if
/// absent); throws one core::ConfigError listing every violation.
void validatePlannerSections(const Scenario& scenario);

/// The effective config of planner `name` (all fields, defaults filled in) as YAML.
[[nodiscard]] YAML::Node describePlannerConfig(const Scenario& scenario, const std::string& name);

/// A factory for the scenario's chosen planner; loads its parameters once (throws
/// core::ConfigError) and copies the config into every planner it creates.
[[nodiscard]] PlannerFactory plannerFactory(const Scenario& scenario);

}  // namespace mrnav::scenario
