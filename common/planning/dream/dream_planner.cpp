#include "planning/dream/dream_planner.hpp"

#include "core/config.hpp"
#include "planning/rlss/collision_queries.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mrnav::planning::dream {
namespace {

bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

void requireWeights(core::Violations& out, const std::string& path,
                    const std::vector<double>& weights, bool non_empty) {
  out.require(!non_empty || !weights.empty(), path, "non-empty", weights.size());
  for (double w : weights) {
    out.require(finiteNonNegative(w), path, "finite and >= 0 in every entry", w);
  }
}

}  // namespace

double searchSpeedCap(const RobotTask& task, const DreamConfig& config) {
  const double root_d = std::sqrt(3.0);
  double cap = task.max_derivative.front() / root_d;
  if (task.max_derivative.size() >= 2 && !config.forward_durations.empty()) {
    const double shortest =
        *std::min_element(config.forward_durations.begin(), config.forward_durations.end());
    cap = std::min(cap, task.max_derivative[1] / root_d * shortest);
  }
  return cap;
}

void DreamConfig::validate(core::Violations& out, const std::string& path) const {
  const auto at = [&path](const char* key) { return core::joinPath(path, key); };
  out.require(finitePositive(desired_horizon), at("desired_horizon"), "finite and > 0",
              desired_horizon);
  out.require(existence_threshold >= 0.0 && existence_threshold <= 1.0, at("existence_threshold"),
              "in [0, 1]", existence_threshold);
  out.require(finitePositive(desired_sampling_step), at("desired_sampling_step"),
              "finite and > 0", desired_sampling_step);
  out.require(finitePositive(search_max_speed), at("search_max_speed"), "finite and > 0",
              search_max_speed);
  out.require(finitePositive(min_search_horizon), at("min_search_horizon"), "finite and > 0",
              min_search_horizon);
  out.require(std::isfinite(horizon_multiplier) && horizon_multiplier >= 1.0,
              at("horizon_multiplier"), "finite and >= 1", horizon_multiplier);
  out.require(!forward_speeds.empty(), at("forward_speeds"), "non-empty", forward_speeds.size());
  for (double s : forward_speeds) {
    out.require(finitePositive(s) && s <= search_max_speed, at("forward_speeds"),
                "in (0, search_max_speed] in every entry", s);
  }
  out.require(forward_durations.size() == forward_speeds.size(), at("forward_durations"),
              "one per forward speed (" + std::to_string(forward_speeds.size()) + ")",
              forward_durations.size());
  for (double t : forward_durations) {
    out.require(finitePositive(t), at("forward_durations"), "finite and > 0 in every entry", t);
  }
  out.require(finitePositive(search_time_limit), at("search_time_limit"), "finite and > 0",
              search_time_limit);
  out.require(finiteNonNegative(teammate_horizon), at("teammate_horizon"), "finite and >= 0",
              teammate_horizon);
  out.require(max_expansions >= 0, at("max_expansions"), ">= 0", max_expansions);
  out.require(bezier_degree >= 1 && bezier_degree <= 30, at("bezier_degree"), "in [1, 30]",
              bezier_degree);
  requireWeights(out, at("energy_weights"), energy_weights, false);
  requireWeights(out, at("position_weights"), position_weights, true);
  requireWeights(out, at("velocity_weights"), velocity_weights, true);
  out.require(finiteNonNegative(constraint_tightening), at("constraint_tightening"),
              "finite and >= 0", constraint_tightening);
  qp.validate(out, at("qp"));
}

DreamPlanner::DreamPlanner(RobotTask task, DreamConfig config)
    : Planner(std::move(task)),
      config_(core::validated(std::move(config), "dream")),
      optimizer_(config_, this->task().continuity) {
  if (this->task().max_derivative.empty() || !(this->task().max_derivative.front() > 0.0)) {
    throw std::invalid_argument("dream: the task needs a positive velocity limit gamma_1");
  }
  (void)geometry::shrinkWorkspace(this->task().workspace, this->task().shape);
}

DreamPlanner::~DreamPlanner() = default;

PlanResult DreamPlanner::doPlan(const Snapshot& snapshot, const core::StopCondition& stop) {
  diagnostics_ = DreamDiagnostics{};
  PlanResult result;
  const RobotTask& task = this->task();
  const auto stopped = [&](const char* where) {
    result.status = PlanStatus::kTimeLimit;
    result.message = std::string("stop condition fired ") + where;
    return result;
  };
  if (stop.stopRequested()) {
    return stopped("before planning");
  }
  const Vector3 p = snapshot.state[0];
  const Vector3 v = task.continuity >= 1 ? snapshot.state[1] : Vector3::Zero();

  // Goal selection (Sec. 6.3.2).
  core::Stopwatch watch;
  diagnostics_.goal = selectGoal(task.desired, task.shape, snapshot.obstacles, p,
                                 config_.desired_horizon, config_.existence_threshold,
                                 config_.desired_sampling_step, scratch_);
  result.stages.push_back({"goal_selection", watch.elapsedS()});

  // Discrete search (Sec. 6.3.3).
  watch.restart();
  SearchInput in;
  in.start = p;
  in.velocity = v;
  in.goal = diagnostics_.goal.goal;
  in.shape = task.shape;
  in.obstacles = snapshot.obstacles;
  in.dynamic = &snapshot.dynamic_obstacles;
  in.teammates = &snapshot.teammate_constraints;
  in.teammate_horizon = config_.teammate_horizon;
  in.teammate_hard_constraints = config_.teammate_hard_constraints;
  in.max_expansions = config_.max_expansions;
  const double cap = config_.cap_search_speed ? searchSpeedCap(task, config_)
                                              : std::numeric_limits<double>::infinity();
  in.max_speed = std::min(config_.search_max_speed, cap);
  for (std::size_t i = 0; i < config_.forward_speeds.size(); ++i) {
    const double speed = std::min(config_.forward_speeds[i], cap);
    const double duration = config_.forward_durations[i];
    bool repeated = false;  // capping can make two actions equal; keep one
    for (std::size_t j = 0; j < in.forward_speeds.size(); ++j) {
      repeated = repeated || (in.forward_speeds[j] == speed && in.forward_durations[j] == duration);
    }
    if (!repeated) {
      in.forward_speeds.push_back(speed);
      in.forward_durations.push_back(duration);
    }
  }
  in.horizon = std::max({config_.min_search_horizon, diagnostics_.goal.goal_time - snapshot.time,
                         config_.horizon_multiplier * (p - in.goal).norm() / in.max_speed});
  diagnostics_.planning_horizon = in.horizon;
  in.positions = rlss::positionBounds(task.workspace, task.shape, 0.0, p);
  const core::StopCondition search_stop =
      stop || core::StopCondition::afterSeconds(config_.search_time_limit);
  SearchResult searched = search_.search(in, search_stop);
  result.stages.push_back({"discrete_search", watch.elapsedS()});
  diagnostics_.search_status = searched.status;
  diagnostics_.expansions = searched.expansions;
  diagnostics_.generated = searched.generated;
  diagnostics_.reopened = searched.reopened;
  if (stop.stopRequested()) {
    return stopped("during the search");
  }
  if (searched.status == SearchStatus::kStopped || searched.path.size() < 2) {
    result.status = PlanStatus::kSearchFailed;
    result.message = "search produced no goal path";
    return result;
  }
  diagnostics_.path = std::move(searched.path);

  // Trajectory optimisation (Sec. 6.3.4).
  watch.restart();
  OptimizationInput opt;
  opt.path = &diagnostics_.path;
  opt.models = &search_.models();
  opt.obstacles = snapshot.obstacles;
  opt.dynamic = &snapshot.dynamic_obstacles;
  opt.teammates = &snapshot.teammate_constraints;
  opt.state = snapshot.state;
  opt.shape = task.shape;
  opt.positions = in.positions.merged(geometry::AlignedBox(in.goal, in.goal));
  opt.max_derivative = task.max_derivative;
  opt.teammate_horizon = config_.teammate_horizon;
  OptimizationResult optimized = optimizer_.optimize(opt, stop);
  result.stages.push_back({"trajectory_optimization", watch.elapsedS()});
  diagnostics_.optimization = optimized.status;
  diagnostics_.static_planes = optimized.static_planes;
  diagnostics_.dynamic_planes = optimized.dynamic_planes;
  diagnostics_.teammate_planes = optimized.teammate_planes;
  diagnostics_.pruned_teammate_planes = optimized.pruned_teammate_planes;
  diagnostics_.skipped_regions = optimized.skipped_regions;
  diagnostics_.qp_variables = optimized.variables;
  diagnostics_.qp_rows = optimized.rows;
  diagnostics_.qp_fallback = optimized.fallback_solve;
  if (optimized.status == OptimizationStatus::kStopped) {
    return stopped("during trajectory optimisation");
  }
  if (!optimized.ok()) {
    result.status = PlanStatus::kOptimizationFailed;
    result.message = std::string(toString(optimized.status)) + ": " + optimized.message;
    return result;
  }
  result.status = PlanStatus::kSuccess;
  result.trajectory = std::move(optimized.trajectory);
  if (searched.status == SearchStatus::kBestEffort) {
    result.message = "search time limit: best-effort path";
  }
  return result;
}

}  // namespace mrnav::planning::dream
