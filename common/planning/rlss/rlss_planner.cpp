#include "planning/rlss/rlss_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "planning/rlss/collision_queries.hpp"
#include "planning/rlss/teammate_planes.hpp"
#include "planning/stall_detector.hpp"

namespace mrnav::planning::rlss {

using core::joinPath;

namespace {

bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
/// Least speed at which braking_segment_retry is tried [m/s].
constexpr double kBrakingSegmentMinSpeed = 0.5;

}  // namespace

const char* toString(RescalingMode m) {
  switch (m) {
    case RescalingMode::kAllPieces:
      return "all_pieces";
    case RescalingMode::kAllButFirst:
      return "all_but_first";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, RescalingMode& m) {
  return core::parseEnumByName(text, m, {RescalingMode::kAllPieces, RescalingMode::kAllButFirst});
}

const char* toString(RlssPreset m) {
  switch (m) {
    case RlssPreset::kDefault:
      return "default";
    case RlssPreset::kDissertation:
      return "dissertation";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, RlssPreset& m) {
  return core::parseEnumByName(text, m, {RlssPreset::kDefault, RlssPreset::kDissertation});
}

const char* toString(ValidityCheck m) {
  switch (m) {
    case ValidityCheck::kExact:
      return "exact";
    case ValidityCheck::kSampled:
      return "sampled";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, ValidityCheck& m) {
  return core::parseEnumByName(text, m, {ValidityCheck::kExact, ValidityCheck::kSampled});
}

RlssConfig effectiveConfig(const RlssConfig& config) {
  if (config.preset != RlssPreset::kDissertation) {
    return config;
  }
  RlssConfig c = config;
  c.goal_time_reference = GoalTimeReference::kClock;
  c.max_search_expansions = std::numeric_limits<int>::max();  // A* is unbounded in the text
  c.stuck_search_factor = 1;
  c.path_hysteresis = 0.0;
  c.stall_path_hysteresis = 0.0;
  c.max_segment_length = 0.0;
  c.min_piece_duration = 0.0;
  c.obstacle_braking_reach = false;
  c.obstacle_cover_check = false;
  c.preferred_distance_mode = PreferredDistanceMode::kTwoSided;
  c.stop_at_desired_end = false;
  c.braking_reserve = false;
  c.braking_reserve_obstacles = false;
  c.velocity_aware_robot_planes = false;
  c.prune_teammate_planes = false;
  c.velocity_aware_obstacle_planes = false;
  c.rescaling_mode = RescalingMode::kAllPieces;
  c.rescaling_warm_start = false;
  c.retry_keeping_first_piece = false;
  c.first_piece_bound = FirstPieceBound::kOff;
  c.braking_segment_retry = false;
  c.stop_in_cell_fallback = false;
  c.soft_stop_fallback = false;
  return c;
}

const char* toString(FirstPieceBound m) {
  switch (m) {
    case FirstPieceBound::kOff:
      return "off";
    case FirstPieceBound::kRetry:
      return "retry";
    case FirstPieceBound::kAlways:
      return "always";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, FirstPieceBound& m) {
  return core::parseEnumByName(
      text, m, {FirstPieceBound::kOff, FirstPieceBound::kRetry, FirstPieceBound::kAlways});
}

const char* toString(PreferredDistanceMode m) {
  switch (m) {
    case PreferredDistanceMode::kTwoSided:
      return "two_sided";
    case PreferredDistanceMode::kOneSided:
      return "one_sided";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, PreferredDistanceMode& m) {
  return core::parseEnumByName(
      text, m, {PreferredDistanceMode::kTwoSided, PreferredDistanceMode::kOneSided});
}

const char* toString(GoalTimeReference m) {
  switch (m) {
    case GoalTimeReference::kClock:
      return "clock";
    case GoalTimeReference::kProgress:
      return "progress";
    case GoalTimeReference::kProgressWhenUnreached:
      return "progress_when_unreached";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, GoalTimeReference& m) {
  return core::parseEnumByName(text, m,
                               {GoalTimeReference::kClock, GoalTimeReference::kProgress,
                                GoalTimeReference::kProgressWhenUnreached});
}

void RlssConfig::validate(core::Violations& out, const std::string& path) const {
  const auto at = [&path](const char* key) { return joinPath(path, key); };
  out.require(finitePositive(planning_horizon), at("planning_horizon"), "finite and > 0",
              planning_horizon);
  out.require(finiteNonNegative(safety_distance), at("safety_distance"), "finite and >= 0",
              safety_distance);
  out.require(finitePositive(goal_search_time_step), at("goal_search_time_step"), "finite and > 0",
              goal_search_time_step);
  out.require(finitePositive(search_step), at("search_step"), "finite and > 0", search_step);
  out.require(finitePositive(replanning_period), at("replanning_period"), "finite and > 0",
              replanning_period);
  out.require(finitePositive(safety_duration) && safety_duration >= replanning_period,
              at("safety_duration"),
              ">= replanning_period (" + std::to_string(replanning_period) + ")", safety_duration);
  out.require(max_search_expansions > 0, at("max_search_expansions"), "> 0", max_search_expansions);
  out.require(stuck_search_factor >= 1, at("stuck_search_factor"), ">= 1", stuck_search_factor);
  out.require(finiteNonNegative(path_hysteresis), at("path_hysteresis"), "finite and >= 0",
              path_hysteresis);
  out.require(finiteNonNegative(stall_path_hysteresis), at("stall_path_hysteresis"),
              "finite and >= 0", stall_path_hysteresis);
  out.require(finitePositive(stall_window), at("stall_window"), "finite and > 0", stall_window);
  out.require(finitePositive(stall_distance), at("stall_distance"), "finite and > 0",
              stall_distance);
  out.require(finiteNonNegative(max_segment_length), at("max_segment_length"), "finite and >= 0",
              max_segment_length);
  out.require(finiteNonNegative(min_piece_duration), at("min_piece_duration"), "finite and >= 0",
              min_piece_duration);
  out.require(bezier_degree >= 1 && bezier_degree <= 30, at("bezier_degree"), "in [1, 30]",
              bezier_degree);
  out.require(finitePositive(obstacle_check_distance), at("obstacle_check_distance"),
              "finite and > 0", obstacle_check_distance);
  out.require(finitePositive(robot_check_distance), at("robot_check_distance"), "finite and > 0",
              robot_check_distance);
  for (std::size_t k = 0; k < energy_weights.size(); ++k) {
    out.require(finiteNonNegative(energy_weights[k]),
                at("energy_weights") + "[" + std::to_string(k) + "]", "finite and >= 0",
                energy_weights[k]);
  }
  for (std::size_t k = 0; k < endpoint_weights.size(); ++k) {
    out.require(finiteNonNegative(endpoint_weights[k]),
                at("endpoint_weights") + "[" + std::to_string(k) + "]", "finite and >= 0",
                endpoint_weights[k]);
  }
  out.require(finiteNonNegative(preferred_distance), at("preferred_distance"), "finite and >= 0",
              preferred_distance);
  out.require(finiteNonNegative(preferred_distance_weight), at("preferred_distance_weight"),
              "finite and >= 0", preferred_distance_weight);
  out.require(finiteNonNegative(constraint_tightening) && constraint_tightening <= 0.01,
              at("constraint_tightening"), "in [0, 0.01]", constraint_tightening);
  out.require(std::isfinite(braking_fraction) && braking_fraction > 0.0 && braking_fraction <= 1.0,
              at("braking_fraction"), "in (0, 1]", braking_fraction);
  out.require(std::isfinite(braking_segment_fraction) && braking_segment_fraction > 0.0 &&
                  braking_segment_fraction <= 1.0,
              at("braking_segment_fraction"), "in (0, 1]", braking_segment_fraction);
  out.require(std::isfinite(robot_plane_braking_fraction) && robot_plane_braking_fraction > 0.0 &&
                  robot_plane_braking_fraction <= 1.0,
              at("robot_plane_braking_fraction"), "in (0, 1]", robot_plane_braking_fraction);
  out.require(finiteNonNegative(braking_weight), at("braking_weight"), "finite and >= 0",
              braking_weight);
  out.require(finiteNonNegative(preferred_distance_one_sided_weight),
              at("preferred_distance_one_sided_weight"), "finite and >= 0",
              preferred_distance_one_sided_weight);
  out.require(std::isfinite(rescaling_factor) && rescaling_factor > 1.0, at("rescaling_factor"),
              "finite and > 1", rescaling_factor);
  out.require(max_rescalings >= 0, at("max_rescalings"), ">= 0", max_rescalings);
}

double RlssConfig::endpointWeight(std::size_t piece) const {
  if (endpoint_weights.empty()) {
    return 0.0;
  }
  return endpoint_weights[std::min(piece, endpoint_weights.size() - 1)];
}

struct RlssPlanner::Impl {
  Impl(const RlssConfig& config, int continuity, double max_acceleration)
      : optimizer(config, continuity, max_acceleration),
        stall(config.stall_window, config.stall_distance) {}
  FreeSpace free_space;
  BestEffortAStar astar;
  TrajectoryOptimizer optimizer;
  std::vector<map::ObstacleBox> scratch;
  std::vector<geometry::AlignedBox> robot_boxes;
  RlssDiagnostics diagnostics;
  /// Progress time along d(t) (GoalTimeReference::kProgress), monotone over calls.
  double progress{0.0};
  /// Route of the last nominal plan (path hysteresis) and the one of the call in progress.
  Points route;
  Points candidate_route;
  /// Rescalings the last nominal plan needed (rescaling_warm_start), 0 after a failed call.
  int last_rescalings{0};
  /// The stall test of stall_path_hysteresis.
  StallDetector stall;
  /// config with the warm start's budget and without the T1 = s retry.
  RlssConfig warm_config;
  /// Positions of the last call (velocity_aware_robot_planes): time, own p, sensed robots by id.
  double last_time{std::numeric_limits<double>::quiet_NaN()};
  Vector3 last_position{Vector3::Zero()};
  std::map<std::uint32_t, Vector3> last_robots;
  /// This call's velocity estimates (NaN: unknown), own and per sensed robot; empty / NaN
  /// while velocity_aware_robot_planes is off.
  Vector3 velocity_estimate{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
  std::vector<Vector3> robot_velocities;
  /// velocity_aware_robot_planes: the unit normal (lower id towards higher id) of the plane
  /// each teammate within r~ had at the last call, by id.
  std::map<std::uint32_t, Vector3> pair_normals;
};

RlssPlanner::RlssPlanner(RobotTask task, RlssConfig config, bool dsht_teammates)
    : Planner(std::move(task)), config_(effectiveConfig(config)), dsht_teammates_(dsht_teammates) {
  core::validateConfig(config_, "rlss");
  const RobotTask& t = this->task();
  if (t.max_derivative.empty()) {
    throw std::invalid_argument("RlssPlanner: the task needs at least the velocity limit gamma_1");
  }
  if (config_.bezier_degree < 2 * t.continuity + 1) {
    throw std::invalid_argument(
        "RlssPlanner: rlss.bezier_degree " + std::to_string(config_.bezier_degree) +
        " must be >= 2 * continuity + 1 = " + std::to_string(2 * t.continuity + 1));
  }
  (void)geometry::shrinkWorkspace(t.workspace, t.shape);
  impl_ = std::make_unique<Impl>(config_, t.continuity,
                                 t.max_derivative.size() >= 2 ? t.max_derivative[1] : 0.0);
  impl_->warm_config = config_;
  impl_->warm_config.retry_keeping_first_piece = false;
}

RlssPlanner::~RlssPlanner() = default;

const RlssDiagnostics& RlssPlanner::lastDiagnostics() const { return impl_->diagnostics; }

/// State of one plan() call shared by its steps.
struct RlssPlanner::Call {
  Call(const Snapshot& s, const core::StopCondition& c) : snapshot(s), stop(c) {}
  const Snapshot& snapshot;
  const core::StopCondition& stop;
  PlanResult result;
  core::Stopwatch watch;
  DiscretePlanningInput discrete;  ///< the search's input (goal and goal time)
  bool end_at_rest{false};         ///< the nominal path's last piece ends at rest
  RescalingResult rescaled;        ///< the outcome of the latest attempt
  /// `result` with `status` and `message`, which the call returns.
  PlanResult fail(PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    return result;
  }
};

PlanResult RlssPlanner::doPlan(const Snapshot& snapshot, const core::StopCondition& stop) {
  impl_->diagnostics = RlssDiagnostics{};
  Call call(snapshot, stop);
  // The steps in order; each returns false when it ended the call (call.result). First the
  // text's goal selection (Alg. 1), discrete planning (Alg. 2), hyperplanes (Alg. 3 lines 2-13)
  // and optimisation with temporal rescaling (Sec. 4.5.3-4.5.4), then the retries of
  // docs/rlss.md while no plan is found; finishCall() returns the plan or, when every attempt
  // failed, the stop-in-cell fallbacks (docs/rlss.md "Fallbacks").
  using Step = bool (RlssPlanner::*)(Call&);
  static constexpr Step kSteps[] = {&RlssPlanner::checkInput,       &RlssPlanner::goalStep,
                                    &RlssPlanner::searchStep,       &RlssPlanner::constraintStep,
                                    &RlssPlanner::nominalAttempt,   &RlssPlanner::firstPieceAttempt,
                                    &RlssPlanner::brakingSegmentAttempt};
  for (const Step step : kSteps) {
    if (!(this->*step)(call)) {
      return std::move(call.result);
    }
  }
  return finishCall(call);
}

bool RlssPlanner::checkInput(Call& call) {
  const Snapshot& snapshot = call.snapshot;
  if (!std::isfinite(snapshot.time)) {
    call.fail(PlanStatus::kInvalidInput, "snapshot.time is not finite");
    return false;
  }
  impl_->robot_boxes.clear();
  for (const SensedRobot& r : snapshot.robots) {
    if (!r.shape.min().allFinite() || !r.shape.max().allFinite()) {
      call.fail(PlanStatus::kInvalidInput,
                "sensed robot " + std::to_string(r.id.value) + " has a non-finite shape");
      return false;
    }
    impl_->robot_boxes.push_back(r.shape);
  }
  if (config_.velocity_aware_robot_planes) {
    estimateVelocities(snapshot);
    chooseTeammatePlanes(snapshot);
  }
  if (call.stop.stopRequested()) {
    call.fail(PlanStatus::kTimeLimit, "stop requested before planning");
    return false;
  }
  return true;
}

GoalSelectionInput RlssPlanner::goalInput(const Snapshot& snapshot) const {
  const RobotTask& task = this->task();
  GoalSelectionInput input;
  input.desired = &task.desired;
  input.shape = task.shape;
  input.workspace = task.workspace;
  input.robots = &impl_->robot_boxes;
  input.obstacles = snapshot.obstacles;
  input.position = snapshot.state[0];
  input.time = snapshot.time;
  return input;
}

bool RlssPlanner::goalStep(Call& call) {
  // Alg. 1.
  const Snapshot& snapshot = call.snapshot;
  const RobotTask& task = this->task();
  call.watch.restart();
  GoalSelectionInput goal_input = goalInput(snapshot);
  if (config_.goal_time_reference != GoalTimeReference::kClock) {
    impl_->progress = trackProgress(task.desired, impl_->progress, config_.planning_horizon,
                                    config_.goal_search_time_step, snapshot.state[0],
                                    snapshot.obstacles, impl_->scratch);
  }
  if (config_.goal_time_reference == GoalTimeReference::kProgress) {
    goal_input.progress_time = impl_->progress;
  }
  impl_->diagnostics.goal = selectGoal(goal_input, config_, impl_->scratch);
  call.result.stages.push_back({"goal_selection", call.watch.elapsedS()});
  if (call.stop.stopRequested()) {
    call.fail(PlanStatus::kTimeLimit, "stop requested after goal selection");
    return false;
  }
  return true;
}

bool RlssPlanner::searchStep(Call& call) {
  // Alg. 2.
  const Snapshot& snapshot = call.snapshot;
  const RobotTask& task = this->task();
  RlssDiagnostics& diag = impl_->diagnostics;
  const Vector3 p = snapshot.state[0];
  call.watch.restart();
  impl_->free_space.reset(
      snapshot.obstacles, impl_->robot_boxes, task.shape,
      positionBounds(task.workspace, task.shape, config_.constraint_tightening, p),
      config_.search_step);
  DiscretePlanningInput& discrete_input = call.discrete;
  discrete_input.goal = diag.goal.goal;
  discrete_input.goal_time = diag.goal.reach_time;
  discrete_input.position = p;
  discrete_input.time = snapshot.time;
  discrete_input.max_speed = task.max_derivative.front();
  if (!impl_->route.empty()) {
    discrete_input.previous_route = &impl_->route;
  }
  diag.stalled = impl_->stall.update(snapshot.time, p, task.desired.eval(task.desired.duration()));
  discrete_input.hysteresis =
      diag.stalled ? std::max(config_.path_hysteresis, config_.stall_path_hysteresis)
                   : config_.path_hysteresis;
  DiscretePlanningResult discrete =
      planDiscretePath(impl_->free_space, impl_->astar, discrete_input, config_, call.stop);
  diag.goal_from_progress = config_.goal_time_reference == GoalTimeReference::kProgress;
  if (config_.goal_time_reference == GoalTimeReference::kProgressWhenUnreached &&
      !discrete.stopped() && discrete.search.status == SearchStatus::kBestEffort) {
    // The clock's goal is out of reach: select and search again a horizon ahead of progress.
    GoalSelectionInput goal_input = goalInput(snapshot);
    goal_input.progress_time = impl_->progress;
    const GoalSelectionResult near = selectGoal(goal_input, config_, impl_->scratch);
    if ((near.goal - diag.goal.goal).norm() > kMinReachGoalLength && near.on_desired &&
        desiredStretchFree(task.desired, impl_->progress, near.goal_time, snapshot.obstacles,
                           impl_->scratch)) {
      diag.goal = near;
      diag.goal_from_progress = true;
      discrete_input.goal = near.goal;
      discrete_input.goal_time = near.reach_time;
      discrete =
          planDiscretePath(impl_->free_space, impl_->astar, discrete_input, config_, call.stop);
    }
  }
  call.result.stages.push_back({"discrete_search", call.watch.elapsedS()});
  diag.search = discrete.search;
  diag.search_widened = discrete.widened;
  diag.path_reused = discrete.reused;
  impl_->candidate_route = std::move(discrete.route);
  diag.path = discrete.path;
  if (discrete.stopped()) {
    call.fail(PlanStatus::kTimeLimit, "stop requested during discrete search");
    return false;
  }
  return true;
}

bool RlssPlanner::constraintStep(Call& call) {
  // Alg. 3 lines 2-13.
  const RobotTask& task = this->task();
  RlssDiagnostics& diag = impl_->diagnostics;
  call.watch.restart();
  OptimizationInput opt_input = optimizationInput(call.snapshot, diag.path);
  opt_input.end_at_rest = config_.stop_at_desired_end && diag.goal.on_desired &&
                          diag.goal.goal_time >= task.desired.duration() &&
                          diag.search.status == SearchStatus::kReachedGoal;
  call.end_at_rest = opt_input.end_at_rest;
  diag.end_at_rest = opt_input.end_at_rest;
  diag.constraints = impl_->optimizer.setConstraints(opt_input);
  if (!diag.constraints.ok()) {
    impl_->last_rescalings = 0;
    call.result.stages.push_back({"optimization", call.watch.elapsedS()});
    const PlanStatus status = diag.constraints.status == ConstraintStatus::kOverlap
                                  ? PlanStatus::kSearchFailed
                                  : PlanStatus::kInvalidInput;
    call.fail(status, "constraint generation: " + diag.constraints.message);
    return false;
  }
  return true;
}

void RlssPlanner::recordSolves(const OptimizationResult& first,
                               const RescalingResult* rescaling) {
  // QP diagnostics: the first solve, then the last rescaling re-solve on top of it.
  RlssDiagnostics& diag = impl_->diagnostics;
  diag.optimization = first.status;
  diag.solver_status = first.solver_status;
  diag.qp_variables = first.variables;
  diag.qp_rows = first.rows;
  diag.qp_iterations = first.iterations;
  if (rescaling != nullptr && rescaling->rescalings > 0) {
    diag.solver_status = rescaling->last_solve.solver_status;
    diag.qp_iterations += rescaling->last_solve.iterations;
  }
}

bool RlssPlanner::nominalAttempt(Call& call) {
  // Alg. 3 lines 14-21 and Sec. 4.5.4 on the nominal path; with rescaling_warm_start from one
  // rescaling step below the last nominal plan's stretch, with first_piece_bound always under
  // the bound.
  const RobotTask& task = this->task();
  RlssDiagnostics& diag = impl_->diagnostics;
  const core::StopCondition& stop = call.stop;
  PlanResult& result = call.result;
  core::Stopwatch& watch = call.watch;
  RescalingResult& rescaled = call.rescaled;
  const int previous_rescalings = std::exchange(impl_->last_rescalings, 0);
  const int warm = config_.rescaling_warm_start &&
                           config_.rescaling_mode == RescalingMode::kAllPieces
                       ? std::clamp(previous_rescalings - 1, 0, config_.max_rescalings)
                       : 0;
  if (config_.first_piece_bound == FirstPieceBound::kAlways && task.max_derivative.size() >= 2) {
    // First-piece acceleration bound in every solve (docs/rlss.md): the warm start is the
    // bounded rescaling's first stretch.
    rescaled = rescaleWithFirstPieceBound(impl_->optimizer, diag.path.durations,
                                          task.max_derivative, config_, stop, warm);
    const double total = watch.elapsedS();
    const double first = std::min(rescaled.first_solve_seconds, total);
    result.stages.push_back({"optimization", first});
    result.stages.push_back({"rescaling", total - first});
    if (rescaled.status == RescalingStatus::kStopped) {
      call.fail(PlanStatus::kTimeLimit, rescaled.message);
      return false;
    }
    diag.optimization = rescaled.last_solve.status;
    diag.solver_status = rescaled.last_solve.solver_status;
    diag.qp_variables = rescaled.last_solve.variables;
    diag.qp_rows = rescaled.last_solve.rows;
    diag.qp_iterations = rescaled.last_solve.iterations;
    diag.first_piece_bound = true;
    if (rescaled.ok() && rescaled.rescalings >= warm) {
      diag.warm_rescalings = warm;
    }
    return true;
  }
  double warm_solve_s = 0.0;    // first warm solve
  double warm_rescale_s = 0.0;  // its rescalings
  if (warm > 0) {
    // The durations equal the text's after `warm` rescalings bit for bit.
    const std::vector<double> stretched =
        stretchDurations(diag.path.durations, config_.rescaling_factor, warm);
    const OptimizationResult first = impl_->optimizer.solve(stretched, stop);
    warm_solve_s = watch.elapsedS();
    watch.restart();
    if (first.status == OptimizationStatus::kStopped) {
      result.stages.push_back({"optimization", warm_solve_s});
      call.fail(PlanStatus::kTimeLimit, "trajectory optimization stopped: " + first.message);
      return false;
    }
    if (first.ok()) {
      impl_->warm_config.max_rescalings = config_.max_rescalings - warm;
      rescaled = rescaleUntilFeasible(impl_->optimizer, first.trajectory, stretched,
                                      task.max_derivative, impl_->warm_config, stop);
      warm_rescale_s = watch.elapsedS();
      watch.restart();
      if (rescaled.status == RescalingStatus::kStopped) {
        result.stages.push_back({"optimization", warm_solve_s});
        result.stages.push_back({"rescaling", warm_rescale_s});
        call.fail(PlanStatus::kTimeLimit, rescaled.message);
        return false;
      }
      if (rescaled.ok()) {
        recordSolves(first, &rescaled);
        diag.warm_rescalings = warm;
        rescaled.rescalings += warm;
        result.stages.push_back({"optimization", warm_solve_s});
        result.stages.push_back({"rescaling", warm_rescale_s});
        return true;
      }
    }
  }
  // The text's steps from Alg. 2's durations (a failed warm attempt counts as optimisation
  // time).
  const OptimizationResult solved = impl_->optimizer.solve(diag.path.durations, stop);
  result.stages.push_back({"optimization", warm_solve_s + warm_rescale_s + watch.elapsedS()});
  recordSolves(solved, nullptr);
  if (!solved.ok()) {
    if (solved.status == OptimizationStatus::kStopped) {
      call.fail(PlanStatus::kTimeLimit, "trajectory optimization stopped: " + solved.message);
      return false;
    }
    result = stopInCell(call.snapshot, stop,
                        call.fail(PlanStatus::kOptimizationFailed,
                                  std::string("trajectory optimization ") +
                                      toString(solved.status) + ": " + solved.message));
    return false;
  }
  watch.restart();
  rescaled = rescaleUntilFeasible(impl_->optimizer, solved.trajectory, diag.path.durations,
                                  task.max_derivative, config_, stop);
  result.stages.push_back({"rescaling", watch.elapsedS()});
  recordSolves(solved, &rescaled);
  return true;
}

bool RlssPlanner::firstPieceAttempt(Call& call) {
  // When piece 1 cannot be brought within the limits by stretching, solve again with its
  // acceleration bounded in the QP (docs/rlss.md "First-piece acceleration bound"); counted
  // as rescaling time.
  call.watch.restart();
  retryFirstPiece(call.rescaled, impl_->diagnostics.path.durations, call.stop);
  call.result.stages.back().seconds += call.watch.elapsedS();
  return true;
}

bool RlssPlanner::brakingSegmentAttempt(Call& call) {
  // The same steps on a path that first goes on along the velocity (docs/rlss.md
  // "Braking-segment retry").
  RescalingResult& rescaled = call.rescaled;
  if (!config_.braking_segment_retry || rescaled.ok() ||
      rescaled.status == RescalingStatus::kStopped) {
    return true;
  }
  RlssDiagnostics& diag = impl_->diagnostics;
  call.watch.restart();
  Points route;
  DiscretePath path;
  RescalingResult braking =
      brakingSegmentRetry(call.snapshot, call.discrete.goal, call.discrete.goal_time,
                          call.end_at_rest, call.stop, route, path);
  call.result.stages.push_back({"braking_retry", call.watch.elapsedS()});
  if (braking.ok() || braking.status == RescalingStatus::kStopped) {
    diag.braking_segment = braking.ok();
    diag.path = std::move(path);
    impl_->candidate_route = std::move(route);
    rescaled = std::move(braking);
  } else {
    rescaled.message += "; braking-segment retry: " + braking.message;
  }
  return true;
}

PlanResult RlssPlanner::finishCall(Call& call) {
  RlssDiagnostics& diag = impl_->diagnostics;
  RescalingResult& rescaled = call.rescaled;
  diag.rescalings = rescaled.rescalings;
  diag.cover_planes = impl_->optimizer.coverPlanes();
  diag.durations = rescaled.durations;
  switch (rescaled.status) {
    case RescalingStatus::kFeasible:
      break;
    case RescalingStatus::kBudgetSpent:
      return stopInCell(call.snapshot, call.stop,
                        call.fail(PlanStatus::kDynamicsViolated, rescaled.message));
    case RescalingStatus::kOptimizationFailed:
      return stopInCell(call.snapshot, call.stop,
                        call.fail(PlanStatus::kOptimizationFailed, rescaled.message));
    case RescalingStatus::kStopped:
      return call.fail(PlanStatus::kTimeLimit, rescaled.message);
  }
  PlanResult& result = call.result;
  result.status = PlanStatus::kSuccess;
  result.trajectory = std::move(rescaled.trajectory);
  impl_->route.swap(impl_->candidate_route);
  // A retry keeping T1 = s counts the first attempt's rescalings too: cap at the budget.
  impl_->last_rescalings = std::min(rescaled.rescalings, config_.max_rescalings);
  return std::move(result);
}

void RlssPlanner::estimateVelocities(const Snapshot& snapshot) {
  // Finite differences of the positions of this call and the last one, so that the ego robot
  // and a teammate estimate both velocities from the same sensed positions (the ego robot's
  // state velocity would differ from its teammate's estimate of it).
  Impl& m = *impl_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double dt = snapshot.time - m.last_time;
  const bool known = dt > 0.0 && dt <= 2.0 * config_.replanning_period;  // false for NaN
  const Vector3 p = snapshot.state[0];
  m.velocity_estimate = known ? Vector3((p - m.last_position) / dt) : Vector3::Constant(nan);
  m.robot_velocities.assign(snapshot.robots.size(), Vector3::Constant(nan));
  for (std::size_t k = 0; k < snapshot.robots.size() && known; ++k) {
    const auto it = m.last_robots.find(snapshot.robots[k].id.value);
    if (it != m.last_robots.end()) {
      m.robot_velocities[k] = (snapshot.robots[k].position - it->second) / dt;
    }
  }
  m.last_time = snapshot.time;
  m.last_position = p;
  m.last_robots.clear();
  for (const SensedRobot& r : snapshot.robots) {
    m.last_robots[r.id.value] = r.position;
  }
}

void RlssPlanner::chooseTeammatePlanes(const Snapshot& snapshot) {
  // Every input in the pair's canonical order (lower id first), so that both robots compute
  // the same plane bit for bit: the ego shape equals the teammate's sensed shape of it.
  Impl& m = *impl_;
  const RobotTask& task = this->task();
  const geometry::AlignedBox body = task.shape.translated(snapshot.state[0]);
  const double decel = config_.robot_plane_braking_fraction *
                       (task.max_derivative.size() >= 2 ? task.max_derivative[1] : 0.0);
  std::map<std::uint32_t, Vector3> normals;
  std::vector<collision::Separation>& planes = m.diagnostics.teammate_planes;
  planes.clear();
  for (std::size_t k = 0; k < snapshot.robots.size(); ++k) {
    const SensedRobot& robot = snapshot.robots[k];
    if (body.distance(robot.shape) > config_.robot_check_distance) {
      planes.emplace_back();  // beyond r~: Alg. 3 skips the robot by the same (symmetric) test
      continue;
    }
    const bool ego_first = task.id.value < robot.id.value;
    TeammatePair pair;
    pair.first = ego_first ? body : robot.shape;
    pair.second = ego_first ? robot.shape : body;
    pair.first_velocity = ego_first ? m.velocity_estimate : m.robot_velocities[k];
    pair.second_velocity = ego_first ? m.robot_velocities[k] : m.velocity_estimate;
    const auto last = m.pair_normals.find(robot.id.value);
    if (last != m.pair_normals.end()) {
      pair.last_normal = last->second;
    }
    collision::Separation sep = teammatePlane(pair, decel);
    if (sep.status == collision::SeparationStatus::kSeparated) {
      normals[robot.id.value] = sep.plane.normal();
    }
    if (!ego_first) {
      sep.plane = sep.plane.flipped();
      std::swap(sep.closest_a, sep.closest_b);
    }
    planes.push_back(sep);
  }
  m.pair_normals.swap(normals);
}

OptimizationInput RlssPlanner::optimizationInput(const Snapshot& snapshot,
                                                const DiscretePath& path) const {
  OptimizationInput input;
  input.path = &path;
  input.robots = &snapshot.robots;
  input.obstacles = snapshot.obstacles;
  input.state = snapshot.state;
  input.shape = task().shape;
  input.workspace = task().workspace;
  if (dsht_teammates_) {
    input.teammate_constraints = &snapshot.teammate_constraints;
    input.max_speed = task().max_derivative.front();
  }
  if (config_.velocity_aware_robot_planes) {
    input.robot_separations = &impl_->diagnostics.teammate_planes;
  }
  return input;
}

void RlssPlanner::retryFirstPiece(RescalingResult& rescaled, const std::vector<double>& durations,
                                  const core::StopCondition& stop) {
  const RobotTask& task = this->task();
  const bool piece_one_failed =
      rescaled.status == RescalingStatus::kOptimizationFailed ||
      (rescaled.status == RescalingStatus::kBudgetSpent && !rescaled.check.piece_violates.empty() &&
       rescaled.check.piece_violates.front());
  if (config_.first_piece_bound != FirstPieceBound::kRetry || !piece_one_failed ||
      task.max_derivative.size() < 2) {
    return;
  }
  RescalingResult retry =
      rescaleWithFirstPieceBound(impl_->optimizer, durations, task.max_derivative, config_, stop);
  if (retry.ok()) {
    impl_->diagnostics.first_piece_bound = true;
    impl_->diagnostics.solver_status = retry.last_solve.solver_status;
  }
  if (retry.ok() || retry.status == RescalingStatus::kStopped) {
    rescaled = std::move(retry);
  } else {
    rescaled.message += "; " + retry.message;
  }
}

RescalingResult RlssPlanner::brakingSegmentRetry(const Snapshot& snapshot, const Vector3& goal,
                                                 double goal_time, bool end_at_rest,
                                                 const core::StopCondition& stop, Points& route,
                                                 DiscretePath& path) {
  const RobotTask& task = this->task();
  RescalingResult out;
  out.status = RescalingStatus::kOptimizationFailed;
  const Vector3 p = snapshot.state[0];
  const double speed = task.continuity >= 1 ? snapshot.state[1].norm() : 0.0;
  const double decel = task.max_derivative.size() >= 2
                           ? config_.braking_segment_fraction * task.max_derivative[1]
                           : 0.0;
  if (!(speed >= kBrakingSegmentMinSpeed) || !(decel > 0.0)) {
    out.message = "not tried (slower than 0.5 m/s or no gamma_2)";
    return out;
  }
  const Vector3 e = p + snapshot.state[1] * (speed / (2.0 * decel));
  FreeSpace& free_space = impl_->free_space;
  if (!free_space.positions().contains(e) || !free_space.segmentFree(p, e)) {
    out.message = "the braking segment is not free";
    return out;
  }
  const SearchResult search = impl_->astar.search(free_space, e, goal, config_.search_step,
                                                  config_.max_search_expansions, stop);
  if (search.status == SearchStatus::kStopped) {
    out.status = RescalingStatus::kStopped;
    out.message = "stop requested during the braking-segment search";
    return out;
  }
  route = extractSegments(e, goal, config_.search_step, search.actions);
  route.insert(route.begin(), p);
  path = timeRoute(route, goal_time - snapshot.time, task.max_derivative.front(), config_);

  OptimizationInput input = optimizationInput(snapshot, path);
  input.end_at_rest = end_at_rest;
  const ConstraintReport constraints = impl_->optimizer.setConstraints(input);
  if (!constraints.ok()) {
    out.message = "constraint generation: " + constraints.message;
    return out;
  }
  const OptimizationResult solved = impl_->optimizer.solve(path.durations, stop);
  if (solved.status == OptimizationStatus::kStopped) {
    out.status = RescalingStatus::kStopped;
    out.message = "trajectory optimization stopped: " + solved.message;
    return out;
  }
  if (solved.ok()) {
    out = rescaleUntilFeasible(impl_->optimizer, solved.trajectory, path.durations,
                               task.max_derivative, config_, stop);
  } else {
    out.message = std::string("trajectory optimization ") + toString(solved.status) + ": " +
                  solved.message;
  }
  retryFirstPiece(out, path.durations, stop);
  return out;
}

PlanResult RlssPlanner::stopInCell(const Snapshot& snapshot, const core::StopCondition& stop,
                                   PlanResult failed) {
  if (!config_.stop_in_cell_fallback || stop.stopRequested()) {
    return failed;
  }
  const RobotTask& task = this->task();
  RlssDiagnostics& diag = impl_->diagnostics;
  core::Stopwatch watch;
  const Vector3 p = snapshot.state[0];
  const double speed = task.continuity >= 1 ? snapshot.state[1].norm() : 0.0;
  const double decel = task.max_derivative.size() >= 2 ? task.max_derivative[1] : 0.0;
  // Long enough to stop at half the acceleration limit; at least 0.5 s.
  const double brake = decel > 0.0 ? std::max(0.5, 2.0 * speed / decel) : 0.5;
  DiscretePath hold;
  hold.endpoints = {p, p, p};
  hold.durations = {config_.safety_duration, brake};

  OptimizationInput input = optimizationInput(snapshot, hold);
  input.end_at_rest = true;
  const ConstraintReport constraints = impl_->optimizer.setConstraints(input);
  PlanResult out = std::move(failed);
  if (!constraints.ok()) {
    out.stages.push_back({"fallback", watch.elapsedS()});
    return out;
  }
  // First with the teammate BSVMs hard; when no stop inside the cell meets the limits, brake as
  // hard as the limits allow with the teammate planes soft (least intrusion, docs/rlss.md).
  RescalingResult rescaled;
  rescaled.status = RescalingStatus::kOptimizationFailed;
  std::string soft_note;
  for (bool soft : {false, true}) {
    // With DSHT constraints (async RLSS) a plan is signalled as satisfying every plane of the
    // active set, and a teammate may drop planes on that signal (docs/dsht.md "Invariant"): a
    // soft plane would break the invariant, so the call fails and the robot keeps its plan.
    if (soft && (!config_.soft_stop_fallback || constraints.robot_planes == 0 || dsht_teammates_)) {
      break;
    }
    impl_->optimizer.setSoftRobotPlanes(soft, decel);
    if (!soft && config_.first_piece_bound == FirstPieceBound::kAlways && decel > 0.0) {
      rescaled = rescaleWithFirstPieceBound(impl_->optimizer, hold.durations, task.max_derivative,
                                            config_, stop);
      if (rescaled.ok()) {
        break;
      }
      out.message += "; stop-in-cell fallback: " + rescaled.message;
      continue;
    }
    const OptimizationResult solved = impl_->optimizer.solve(hold.durations, stop);
    if (!solved.ok()) {
      out.message +=
          std::string("; ") + (soft ? "soft " : "") + "stop-in-cell fallback: " + solved.message;
      continue;
    }
    rescaled = rescaleUntilFeasible(impl_->optimizer, solved.trajectory, hold.durations,
                                    task.max_derivative, config_, stop);
    if (rescaled.ok()) {
      if (soft) {
        soft_note =
            " (teammate planes soft, intrusion " +
            std::to_string(rescaled.rescalings > 0 ? rescaled.last_solve.robot_plane_intrusion
                                                   : solved.robot_plane_intrusion) +
            " m)";
      }
      break;
    }
    out.message +=
        std::string("; ") + (soft ? "soft " : "") + "stop-in-cell fallback: " + rescaled.message;
  }
  impl_->optimizer.setSoftRobotPlanes(false);
  out.stages.push_back({"fallback", watch.elapsedS()});
  if (!rescaled.ok()) {
    return out;
  }
  diag.fallback = true;
  diag.path = hold;
  diag.constraints = constraints;
  diag.durations = rescaled.durations;
  out.status = PlanStatus::kSuccess;
  out.fallback = true;
  out.message = "stop-in-cell fallback" + soft_note + " after: " + out.message;
  out.trajectory = std::move(rescaled.trajectory);
  return out;
}

}  // namespace mrnav::planning::rlss
