#pragma once
/// Planner construction for the batch lab: planner name + task + YAML parameter section ->
/// planning::Planner, with the section loaded strictly into the planner's config struct.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>

#include "planning/planner.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::lab {

/// Creates the planner of one robot; called once per robot per run.
using PlannerFactory =
    std::function<std::unique_ptr<planning::Planner>(const planning::RobotTask&)>;

/// Parses a planner name; throws core::ConfigError on `path` listing the known names.
[[nodiscard]] scenario::PlannerKind parsePlannerName(const std::string& name,
                                                     const std::string& path = "planner.name");

/// Builds planner `kind` for `task` with parameters `params` (a map or null for defaults),
/// loaded by core::loadConfig into RlssConfig / EbvcConfig. Throws core::ConfigError naming
/// `planner.<name>.<key>` for unknown keys or invalid values, and std::invalid_argument when the
/// planner rejects the task.
[[nodiscard]] std::unique_ptr<planning::Planner> makePlanner(scenario::PlannerKind kind,
                                                             planning::RobotTask task,
                                                             const YAML::Node& params);
/// makePlanner() by name; throws core::ConfigError for an unknown name.
[[nodiscard]] std::unique_ptr<planning::Planner> makePlanner(const std::string& name,
                                                             planning::RobotTask task,
                                                             const YAML::Node& params);

/// The parameter section of `kind` as the lab uses it: the scenario's section plus the values
/// the scenario owns (RLSS `replanning_period` = the scenario's replanning period; a different
/// explicit value is a core::ConfigError).
[[nodiscard]] YAML::Node effectivePlannerParams(const scenario::Scenario& scenario,
                                                scenario::PlannerKind kind);

/// Loads every planner section present in the scenario (and the chosen planner's, even if
/// absent) into its config struct; throws one core::ConfigError listing every violation.
void validatePlannerSections(const scenario::Scenario& scenario);

/// The effective config of planner `kind` (all fields, defaults filled in) as YAML.
[[nodiscard]] YAML::Node describePlannerConfig(const scenario::Scenario& scenario,
                                               scenario::PlannerKind kind);

/// A factory for the scenario's chosen planner; loads its parameters once (throws
/// core::ConfigError) and copies the config into every planner it creates.
[[nodiscard]] PlannerFactory plannerFactory(const scenario::Scenario& scenario);

}  // namespace mrnav::lab
