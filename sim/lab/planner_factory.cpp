#include "lab/planner_factory.hpp"

#include <cmath>
#include <sstream>

#include "core/config.hpp"
#include "planning/bvc/ebvc_planner.hpp"
#include "planning/rlss/rlss_planner.hpp"

namespace mrnav::lab {
namespace {

using scenario::PlannerKind;

std::string sectionPath(PlannerKind kind) {
  return std::string("planner.") + scenario::toString(kind);
}

/// Every field of the chosen planner's config, loaded strictly.
struct LoadedConfig {
  planning::rlss::RlssConfig rlss;
  planning::bvc::EbvcConfig ebvc;
};

LoadedConfig loadFor(PlannerKind kind, const YAML::Node& params) {
  LoadedConfig loaded;
  switch (kind) {
    case PlannerKind::kRlss:
      loaded.rlss = core::loadConfig<planning::rlss::RlssConfig>(params, sectionPath(kind));
      break;
    case PlannerKind::kEbvc:
      loaded.ebvc = core::loadConfig<planning::bvc::EbvcConfig>(params, sectionPath(kind));
      break;
  }
  return loaded;
}

std::unique_ptr<planning::Planner> construct(PlannerKind kind, planning::RobotTask task,
                                             const LoadedConfig& loaded) {
  switch (kind) {
    case PlannerKind::kRlss:
      return std::make_unique<planning::rlss::RlssPlanner>(std::move(task), loaded.rlss);
    case PlannerKind::kEbvc:
      return std::make_unique<planning::bvc::EbvcPlanner>(std::move(task), loaded.ebvc);
  }
  throw std::invalid_argument("makePlanner: unknown planner kind");
}

}  // namespace

PlannerKind parsePlannerName(const std::string& name, const std::string& path) {
  PlannerKind kind{};
  if (scenario::parseEnum(name, kind)) {
    return kind;
  }
  std::string known;
  for (PlannerKind k : scenario::allPlannerKinds()) {
    known += (known.empty() ? "" : ", ") + std::string(scenario::toString(k));
  }
  throw core::ConfigError(
      {path + ": unknown planner '" + name + "' (expected one of: " + known + ")"});
}

std::unique_ptr<planning::Planner> makePlanner(PlannerKind kind, planning::RobotTask task,
                                               const YAML::Node& params) {
  return construct(kind, std::move(task), loadFor(kind, params));
}

std::unique_ptr<planning::Planner> makePlanner(const std::string& name, planning::RobotTask task,
                                               const YAML::Node& params) {
  return makePlanner(parsePlannerName(name), std::move(task), params);
}

YAML::Node effectivePlannerParams(const scenario::Scenario& scenario, PlannerKind kind) {
  const YAML::Node& given = scenario.planner.params(kind);
  YAML::Node params =
      given.IsDefined() && !given.IsNull() ? YAML::Clone(given) : YAML::Node(YAML::NodeType::Map);
  switch (kind) {
    case PlannerKind::kRlss: {
      const YAML::Node& const_params = params;
      const YAML::Node period = const_params["replanning_period"];
      if (!period.IsDefined()) {
        params["replanning_period"] = scenario.replanning_period;
      } else {
        double value = 0.0;
        const bool numeric = period.IsScalar() && YAML::convert<double>::decode(period, value);
        if (numeric && std::abs(value - scenario.replanning_period) > 1e-12) {
          std::ostringstream msg;
          msg << sectionPath(kind) << ".replanning_period: must equal replanning_period ("
              << scenario.replanning_period << ") or be omitted, got " << value;
          throw core::ConfigError({msg.str()});
        }
      }
      break;
    }
    case PlannerKind::kEbvc:
      break;
  }
  return params;
}

void validatePlannerSections(const scenario::Scenario& scenario) {
  std::vector<std::string> problems;
  for (PlannerKind kind : scenario::allPlannerKinds()) {
    const YAML::Node& given = scenario.planner.params(kind);
    const bool present = given.IsDefined() && !given.IsNull();
    if (!present && kind != scenario.planner.name) {
      continue;
    }
    try {
      (void)loadFor(kind, effectivePlannerParams(scenario, kind));
    } catch (const core::ConfigError& e) {
      problems.insert(problems.end(), e.violations().begin(), e.violations().end());
    }
  }
  if (!problems.empty()) {
    throw core::ConfigError(problems);
  }
}

YAML::Node describePlannerConfig(const scenario::Scenario& scenario, PlannerKind kind) {
  const LoadedConfig loaded = loadFor(kind, effectivePlannerParams(scenario, kind));
  switch (kind) {
    case PlannerKind::kRlss:
      return YAML::Load(core::describeConfig(loaded.rlss));
    case PlannerKind::kEbvc:
      return YAML::Load(core::describeConfig(loaded.ebvc));
  }
  return YAML::Node();
}

PlannerFactory plannerFactory(const scenario::Scenario& scenario) {
  const PlannerKind kind = scenario.planner.name;
  const LoadedConfig loaded = loadFor(kind, effectivePlannerParams(scenario, kind));
  return [kind, loaded](const planning::RobotTask& task) { return construct(kind, task, loaded); };
}

}  // namespace mrnav::lab
