#pragma once
/// The one list of medium-horizon planners (conventions: "Where kinds multiply, register them
/// once"). Every caller that needs a planner by name — scenario loading, `mrnav-experiment
/// validate`, reports, the lab and the planner service — asks this registry; nothing else
/// switches on a planner kind. Adding a planner is one folder under common/planning and one line
/// in registry.cpp.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/dsht/mutual_separation.hpp"
#include "planning/planner.hpp"

namespace mrnav::planning {

/// What the run gives a planner besides its own parameter section.
struct PlannerContext {
  /// The scenario's replanning period [s]: planners whose config has `replanning_period` take
  /// this value (an explicit, different value in the section is a core::ConfigError).
  double replanning_period{0.1};
};

/// A planner with its parameters loaded: creates one planner per robot, each with a copy of the
/// same config.
class LoadedPlanner {
 public:
  virtual ~LoadedPlanner() = default;
  /// Builds the planner of one robot; throws std::invalid_argument when it rejects the task.
  [[nodiscard]] virtual std::unique_ptr<Planner> create(RobotTask task) const = 0;
  /// The effective config (every field, defaults filled in) as YAML.
  [[nodiscard]] virtual YAML::Node describe() const = 0;
};

/// How a planner senses dynamic obstacles (Sec. 6.4.3: each baseline gets them its own way).
enum class DynamicObstacleInput {
  /// Snapshot::dynamic_obstacles with the behaviour predictions (DREAM, Sec. 6.4.1.2).
  kPredicted,
  /// Snapshot::dynamic_obstacles with current positions and velocities only, no behaviours
  /// (SBC, Sec. 6.4.3.3).
  kCurrentState,
  /// Appended to Snapshot::robots as robots at their current positions, with ids from
  /// kDynamicObstacleRobotIdBase (RLSS, Sec. 6.4.3.2).
  kAsRobots,
};

/// Robot id of dynamic obstacle j when it is passed as a robot (DynamicObstacleInput::kAsRobots).
inline constexpr std::uint32_t kDynamicObstacleRobotIdBase = 1000000;

/// One registered planner kind.
struct PlannerEntry {
  std::string name;         ///< key in scenario files (`planner.name`, section `planner.<name>`)
  std::string label;        ///< how tables name it ("RLSS", "eBVC")
  std::string description;  ///< one line for --help and docs
  /// Obstacle avoidance is guaranteed for this prefix of a plan [s] (infinity = the whole plan;
  /// eBVC constrains obstacles only within its check distance, so only its executed first step).
  double obstacle_guarantee_s{std::numeric_limits<double>::infinity()};
  /// The planner keeps its plans out of the static obstacles of Snapshot::obstacles. BVC and
  /// AsyncBVC do not (Ch. 5 is obstacle-free); the conformance suite skips its obstacle tests
  /// for them.
  bool avoids_static_obstacles{true};
  /// Set when the planner avoids teammates through Snapshot::teammate_constraints (the active
  /// sets of DSHTs built with this Omega, Sec. 5.5) instead of Snapshot::robots: whoever runs it
  /// (the lab, a planner service) keeps one dsht::HyperplaneTrajectories per robot with this
  /// separator and exchanges the success signals.
  std::optional<dsht::SeparatorKind> dsht_separator;
  /// How whoever runs the planner hands it the sensed dynamic obstacles.
  DynamicObstacleInput dynamic_obstacles{DynamicObstacleInput::kAsRobots};
  /// Loads `params` (a map, or null for defaults) strictly into the planner's config; violations
  /// are reported under `path` (e.g. "planner.rlss") in one core::ConfigError.
  std::function<std::shared_ptr<const LoadedPlanner>(const YAML::Node& params,
                                                     const std::string& path,
                                                     const PlannerContext& context)>
      load;
};

/// Every registered planner, in registration order.
[[nodiscard]] const std::vector<PlannerEntry>& plannerRegistry();
/// The registered names, in registration order.
[[nodiscard]] std::vector<std::string> plannerNames();
/// The names joined by ", " (for messages).
[[nodiscard]] std::string plannerNameList();
/// The entry called `name`, or null.
[[nodiscard]] const PlannerEntry* findPlanner(const std::string& name);
/// The entry called `name`; throws core::ConfigError on `path` listing the known names.
[[nodiscard]] const PlannerEntry& plannerEntry(const std::string& name,
                                               const std::string& path = "planner.name");

}  // namespace mrnav::planning
