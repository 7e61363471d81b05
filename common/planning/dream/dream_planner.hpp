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
  int skipped_regions{0};
  int qp_variables{0};
  int qp_rows{0};
};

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
