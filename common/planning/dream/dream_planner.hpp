#pragma once
/// DREAM: decentralized real-time asynchronous probabilistic trajectory planning for
/// multi-robot teams among static obstacles with existence probabilities, interactive dynamic
/// obstacles with behaviour hypotheses, and DSHT teammate constraints (Ch. 6, Sec. 6.3).

#include "planning/dream/discrete_search.hpp"
#include "planning/dream/dream_config.hpp"
#include "planning/dream/goal_selection.hpp"
#include "planning/dream/trajectory_optimization.hpp"
#include "planning/planner.hpp"

#include <memory>

namespace mrnav::planning::dream {

/// What each stage of the last plan() call produced; stages that did not run keep defaults.
struct DreamDiagnostics {
  GoalSelection goal;
  double planning_horizon{0.0};  ///< tau' [s]
  SearchStatus search_status{SearchStatus::kStopped};
  int expansions{0};
  int generated{0};
  int reopened{0};
  /// The discrete path given to the QP (x1..xN without ROTATE states).
  std::vector<PathState> path;
  OptimizationStatus optimization{OptimizationStatus::kInvalidInput};
  int static_planes{0};
  int dynamic_planes{0};
  int teammate_planes{0};
  int pruned_teammate_planes{0};  ///< of teammate_planes, dropped by teammate plane pruning
  int skipped_regions{0};
  int qp_variables{0};
  int qp_rows{0};
  bool qp_fallback{false};  ///< the QP was re-solved with the dense IPM (qp_fallback)
};

/// Prefix of a plan [s] that DREAM keeps out of static obstacles (the registry's
/// obstacle_guarantee_s): a plan avoids every obstacle its discrete path avoids (Sec. 6.3.4),
/// and an obstacle that no path found within T_search avoids is a cost, not a constraint. The
/// search minimises the integrated collision probability, so unavoidable collisions come as
/// late as the path allows; its first FORWARD duration (0.5 s) is the prefix this relies on
/// (docs/dream.md "Obstacle guarantee").
inline constexpr double kObstacleGuaranteeSeconds = 0.5;

/// The cap of the search speeds with cap_search_speed (docs/dream.md "Search speeds"): the
/// per-axis speed limit gamma_1 / sqrt(3) of the QP, and the speed the per-axis acceleration
/// limit gamma_2 / sqrt(3) reaches within the shortest FORWARD duration.
[[nodiscard]] double searchSpeedCap(const RobotTask& task, const DreamConfig& config);

/// DREAM behind the common Planner interface: goal selection (Sec. 6.3.2), cost-algebraic A*
/// (Sec. 6.3.3) and trajectory optimisation (Sec. 6.3.4). Reads Snapshot::state, obstacles
/// (with existence probabilities), dynamic_obstacles and teammate_constraints; ignores robots
/// and previous. A failed call returns its status (the caller keeps the previous plan, Sec.
/// 6.3). Throws core::ConfigError for an invalid config and std::invalid_argument when the task
/// does not fit it (bezier_degree < 2c + 1, no velocity limit, a shape that does not fit the
/// workspace). One instance per robot, not thread-safe.
class DreamPlanner final : public Planner {
 public:
  DreamPlanner(RobotTask task, DreamConfig config);
  ~DreamPlanner() override;
  [[nodiscard]] const char* name() const override { return "dream"; }
  [[nodiscard]] const DreamConfig& config() const { return config_; }
  [[nodiscard]] const DreamDiagnostics& lastDiagnostics() const { return diagnostics_; }

 private:
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;

  DreamConfig config_;
  DreamSearch search_;
  TrajectoryOptimizer optimizer_;
  DreamDiagnostics diagnostics_;
  std::vector<map::ObstacleBox> scratch_;
};

}  // namespace mrnav::planning::dream
