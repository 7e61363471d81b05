#include "lab/run_support.hpp"

#include <algorithm>
#include <cmath>

#include "map/obstacle_map.hpp"

namespace mrnav::lab::detail {
namespace {

void addStage(std::vector<StageStats>& stages, const planning::StageTiming& timing) {
  auto it = std::find_if(stages.begin(), stages.end(),
                         [&](const StageStats& s) { return s.stage == timing.stage; });
  if (it == stages.end()) {
    stages.push_back(StageStats{timing.stage, 0, 0.0, 0.0});
    it = std::prev(stages.end());
  }
  ++it->calls;
  it->total_s += timing.seconds;
  it->max_s = std::max(it->max_s, timing.seconds);
}

}  // namespace

Motion::Motion(splines::PiecewiseBezier trajectory, double base)
    : trajectory_(std::move(trajectory)),
      base_(base),
      hold_(trajectory_.eval(trajectory_.duration())),
      speed_bound_(trajectory_.maxDerivativeNormBound(1)) {}

std::vector<Vector3> Motion::state(double t, int continuity) const {
  std::vector<Vector3> s(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
  const double local = t - base_;
  if (trajectory_.empty() || local >= trajectory_.duration()) {
    s[0] = hold_;
    return s;
  }
  for (int k = 0; k <= continuity; ++k) {
    s[static_cast<std::size_t>(k)] = trajectory_.derivative(local, k);
  }
  return s;
}

splines::PiecewiseBezier Motion::previous(double t) const {
  if (trajectory_.empty()) {
    return {};
  }
  return trajectory_.tail(std::max(0.0, t - base_));
}

PlanBook::PlanBook(std::size_t robots)
    : iterations_(robots, 0),
      failures_(robots, 0),
      fallbacks_(robots, 0),
      holds_(robots, 0),
      planning_seconds_(robots, 0.0),
      start_infeasible_streak_(robots, false) {}

bool PlanBook::record(RunResult& result, std::size_t i, double t, planning::PlanResult& plan) {
  ++iterations_[i];
  planning_seconds_[i] += plan.total_seconds;
  result.planning.call_seconds.push_back(plan.total_seconds);
  for (const planning::StageTiming& stage : plan.stages) {
    addStage(result.planning.stages, stage);
  }
  ++status_counts_[planning::toString(plan.status)];
  start_infeasible_streak_[i] = !plan.ok() && plan.start_infeasible;
  if (plan.ok() && plan.fallback) {
    ++failures_[i];
    ++fallbacks_[i];
    result.failures.push_back(
        PlanFailure{static_cast<std::uint32_t>(i), t, "fallback", plan.message});
    return true;
  }
  if (plan.ok()) {
    return true;
  }
  ++failures_[i];
  result.failures.push_back(PlanFailure{static_cast<std::uint32_t>(i), t,
                                        planning::toString(plan.status), std::move(plan.message)});
  return false;
}

void PlanBook::finish(RunResult& result, const scenario::RunSetup& world) const {
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    metrics::RobotOutcome& o = result.robots[i];
    o.id = world.robots[i].task.id;
    o.planning_iterations = iterations_[i];
    o.planning_failures = failures_[i];
    o.planning_fallbacks = fallbacks_[i];
    o.planning_seconds = planning_seconds_[i];
    o.planning_holds = holds_[i];
    o.desired_fallback = world.robots[i].desired_fallback;
    o.sync_deadlocked = o.deadlocked && start_infeasible_streak_[i];
  }
  result.planning.status_counts.assign(status_counts_.begin(), status_counts_.end());
}

Team::Team(const scenario::RunSetup& world, const scenario::PlannerFactory& factory) {
  planners.reserve(world.robots.size());
  motions.reserve(world.robots.size());
  for (const scenario::RobotSetup& robot : world.robots) {
    planners.push_back(factory(robot.task));
    motions.emplace_back(robot.start);
    bodies.push_back(metrics::RobotBody{robot.task.shape, robot.goal});
  }
}

const Points& Team::positionsAt(double t) {
  positions_.resize(motions.size());
  for (std::size_t i = 0; i < motions.size(); ++i) {
    positions_[i] = motions[i].position(t);
  }
  return positions_;
}

void recordWorld(const scenario::RunSetup& world, const RunOptions& options, RunResult& result) {
  result.seed = world.seed;
  result.prior_is_obstacles = world.prior_is_obstacles;
  if (options.record_maps) {
    for (const map::ObstacleBox& b : world.obstacles->boxes()) {
      result.obstacle_boxes.push_back(b.box);
    }
    if (!world.prior_is_obstacles) {
      for (const map::ObstacleBox& b : world.prior->boxes()) {
        result.prior_boxes.push_back(b.box);
      }
    }
  }
  if (!options.record_trajectories) {
    return;
  }
  for (const scenario::RobotSetup& robot : world.robots) {
    const splines::PiecewiseBezier& d = robot.task.desired;
    double t = 0.0;
    for (const splines::Bezier& piece : d.pieces()) {
      result.desired.push_back(
          TrajectorySample{robot.task.id.value, t, piece.controlPoints().front()});
      t += piece.duration();
    }
    result.desired.push_back(
        TrajectorySample{robot.task.id.value, d.duration(), d.eval(d.duration())});
  }
}

const Points& Team::velocitiesAt(double t) {
  velocities_.resize(motions.size());
  for (std::size_t i = 0; i < motions.size(); ++i) {
    velocities_[i] = motions[i].state(t, 1)[1];
  }
  return velocities_;
}

void sampleInterval(metrics::MetricsRecorder& recorder, const scenario::SimulationConfig& sim,
                    double t, double length, double t_end, double v_max,
                    const std::function<const Points&(double)>& positions_at,
                    RunObserver* observer, ObstacleWorld* obstacles,
                    const std::function<const Points&(double)>& velocities_at) {
  const bool dynamic = obstacles != nullptr && obstacles->active();
  if (dynamic) {
    v_max += obstacles->speedCap();
  }
  const double wanted = std::ceil(v_max * length / sim.collision_sample_distance);
  const auto substeps = static_cast<std::size_t>(
      std::clamp(std::isfinite(wanted) ? wanted : 1e18, 1.0,
                 static_cast<double>(sim.max_samples_per_period)));
  for (std::size_t j = 1; j <= substeps; ++j) {
    const double tj = j == substeps
                          ? t_end
                          : t + length * static_cast<double>(j) / static_cast<double>(substeps);
    const Points& positions = positions_at(tj);
    if (dynamic) {
      obstacles->advanceTo(tj, positions, velocities_at(tj));
      recorder.record(tj, positions, obstacles->trueBoxes());
    } else {
      recorder.record(tj, positions);
    }
    if (observer != nullptr) {
      observer->sampled(tj, positions, recorder);
    }
  }
}

TrajectoryOutput::TrajectoryOutput(bool enabled, double period, std::size_t robots)
    : enabled_(enabled), period_(period), robots_(robots) {}

void TrajectoryOutput::until(double t_end, bool inclusive,
                             const std::function<const Points&(double)>& positions_at,
                             RunResult& result) {
  if (!enabled_) {
    return;
  }
  while (true) {
    const double t = static_cast<double>(next_) * period_;
    if (inclusive ? t > t_end + kTimeEpsilon : t >= t_end - kTimeEpsilon) {
      break;
    }
    const Points& positions = positions_at(t);
    for (std::size_t i = 0; i < robots_; ++i) {
      result.executed.push_back(TrajectorySample{static_cast<std::uint32_t>(i), t, positions[i]});
    }
    ++next_;
  }
}

void TrajectoryOutput::finish(double t, const std::function<const Points&(double)>& positions_at,
                              RunResult& result) {
  until(t, true, positions_at, result);
  if (enabled_ &&
      (next_ == 0 || static_cast<double>(next_ - 1) * period_ < t - kTimeEpsilon)) {
    const Points& positions = positions_at(t);
    for (std::size_t i = 0; i < robots_; ++i) {
      result.executed.push_back(TrajectorySample{static_cast<std::uint32_t>(i), t, positions[i]});
    }
  }
}

}  // namespace mrnav::lab::detail
