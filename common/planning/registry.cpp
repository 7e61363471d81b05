#include "planning/registry.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "core/config.hpp"
#include "planning/bvc/bvc_planner.hpp"
#include "planning/bvc/ebvc_planner.hpp"
#include "planning/dream/dream_planner.hpp"
#include "planning/rlss/rlss_planner.hpp"
#include "planning/sbc/sbc_planner.hpp"

namespace mrnav::planning {
namespace {

/// Whether Config has a `replanning_period` member the run owns.
template <class Config, class = void>
struct HasReplanningPeriod : std::false_type {};
template <class Config>
struct HasReplanningPeriod<Config, std::void_t<decltype(std::declval<Config&>().replanning_period)>>
    : std::true_type {};

/// Fills the keys the run owns into the section (or checks an explicit value against them).
template <class Config>
YAML::Node withContext(const YAML::Node& given, const std::string& path,
                       const PlannerContext& context) {
  YAML::Node params =
      given.IsDefined() && !given.IsNull() ? YAML::Clone(given) : YAML::Node(YAML::NodeType::Map);
  if constexpr (HasReplanningPeriod<Config>::value) {
    const YAML::Node& const_params = params;
    const YAML::Node period = const_params["replanning_period"];
    if (!period.IsDefined()) {
      params["replanning_period"] = context.replanning_period;
    } else {
      double value = 0.0;
      const bool numeric = period.IsScalar() && YAML::convert<double>::decode(period, value);
      if (numeric && std::abs(value - context.replanning_period) > 1e-12) {
        std::ostringstream msg;
        msg << path << ".replanning_period: must equal replanning_period ("
            << context.replanning_period << ") or be omitted, got " << value;
        throw core::ConfigError({msg.str()});
      }
    }
  }
  return params;
}

/// Constructs PlannerType(task, config, extra...) for a fixed constructor argument list.
template <class PlannerType, auto... Extra>
struct Construct {
  template <class Config>
  static std::unique_ptr<Planner> make(RobotTask task, const Config& config) {
    return std::make_unique<PlannerType>(std::move(task), config, Extra...);
  }
};

template <class Config, class Maker>
class Loaded final : public LoadedPlanner {
 public:
  explicit Loaded(Config config) : config_(std::move(config)) {}
  std::unique_ptr<Planner> create(RobotTask task) const override {
    return Maker::make(std::move(task), config_);
  }
  YAML::Node describe() const override { return YAML::Load(core::describeConfig(config_)); }

 private:
  Config config_;
};

/// The registry entry of a planner type constructed from (RobotTask, Config, Extra...).
template <class Config, class PlannerType, auto... Extra>
PlannerEntry entry(std::string name, std::string label, std::string description,
                   double obstacle_guarantee_s = std::numeric_limits<double>::infinity()) {
  PlannerEntry e;
  e.name = std::move(name);
  e.label = std::move(label);
  e.description = std::move(description);
  e.obstacle_guarantee_s = obstacle_guarantee_s;
  e.load = [](const YAML::Node& params, const std::string& path, const PlannerContext& context) {
    const YAML::Node effective = withContext<Config>(params, path, context);
    return std::shared_ptr<const LoadedPlanner>(
        std::make_shared<Loaded<Config, Construct<PlannerType, Extra...>>>(
            core::loadConfig<Config>(effective, path)));
  };
  return e;
}

/// `e` for a planner that ignores static obstacles.
PlannerEntry withoutObstacles(PlannerEntry e) {
  e.avoids_static_obstacles = false;
  return e;
}

/// `e` for a planner that avoids teammates with DSHT constraints built with `separator`.
PlannerEntry withDsht(PlannerEntry e, dsht::SeparatorKind separator) {
  e.dsht_separator = separator;
  return e;
}

/// `e` for a planner that gets dynamic obstacles as `input` says (PlannerEntry::dynamic_obstacles).
PlannerEntry withDynamicObstacles(PlannerEntry e, DynamicObstacleInput input) {
  e.dynamic_obstacles = input;
  return e;
}

}  // namespace

const std::vector<PlannerEntry>& plannerRegistry() {
  static const std::vector<PlannerEntry> entries = {
      // RLSS avoids dynamic obstacles as robots at their current positions (Sec. 6.4.3.2).
      withDynamicObstacles(entry<rlss::RlssConfig, rlss::RlssPlanner>(
                               "rlss", "RLSS", "buffered-SVM planning without communication (Ch. 4)"),
                           DynamicObstacleInput::kAsRobots),
      entry<bvc::EbvcConfig, bvc::EbvcPlanner>(
          "ebvc", "eBVC", "extended buffered Voronoi cell MPC baseline (Sec. 4.6.3.1)", 0.1),
      withoutObstacles(entry<bvc::BvcConfig, bvc::BvcPlanner>(
          "bvc", "BVC", "buffered Voronoi cell MPC, synchronous, obstacle-free (Sec. 5.6.1)")),
      withDsht(withoutObstacles(entry<bvc::BvcConfig, bvc::AsyncBvcPlanner>(
                   "async_bvc", "AsyncBVC",
                   "BVC on Voronoi hyperplane trajectories, obstacle-free (Sec. 5.6.2)")),
               dsht::SeparatorKind::kVoronoi),
      withDsht(entry<rlss::RlssConfig, rlss::RlssPlanner, true>(
                   "async_rlss", "async RLSS",
                   "RLSS with DSHT teammate constraints on the whole plan (Ch. 4 + Sec. 5.5)"),
               dsht::SeparatorKind::kSvm),
      // DREAM reasons over predicted behaviour models of dynamic obstacles (Sec. 6.3).
      withDynamicObstacles(withDsht(entry<dream::DreamConfig, dream::DreamPlanner>(
                                        "dream", "DREAM",
                                        "probabilistic planning among interactive dynamic obstacles (Ch. 6)",
                                        dream::kObstacleGuaranteeSeconds),
                                    dsht::SeparatorKind::kSvm),
                           DynamicObstacleInput::kPredicted),
      // SBC filters against the current positions and velocities of dynamic obstacles (Sec. 6.4.3.3).
      withDynamicObstacles(entry<sbc::SbcPlannerConfig, sbc::SbcPlanner>(
                               "sbc", "SBC",
                               "safety barrier certificates tracking the desired trajectory (Sec. 6.4.3.3)"),
                           DynamicObstacleInput::kCurrentState),
  };
  return entries;
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : plannerRegistry()) {
    names.push_back(e.name);
  }
  return names;
}

std::string plannerNameList() {
  std::string list;
  for (const PlannerEntry& e : plannerRegistry()) {
    list += (list.empty() ? "" : ", ") + e.name;
  }
  return list;
}

const PlannerEntry* findPlanner(const std::string& name) {
  for (const PlannerEntry& e : plannerRegistry()) {
    if (e.name == name) {
      return &e;
    }
  }
  return nullptr;
}

const PlannerEntry& plannerEntry(const std::string& name, const std::string& path) {
  if (const PlannerEntry* e = findPlanner(name)) {
    return *e;
  }
  throw core::ConfigError(
      {path + ": unknown planner '" + name + "' (expected one of: " + plannerNameList() + ")"});
}

}  // namespace mrnav::planning
