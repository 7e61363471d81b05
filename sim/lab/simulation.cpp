#include "lab/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "core/stop_condition.hpp"
#include "map/obstacle_map.hpp"

namespace mrnav::lab {
namespace {

constexpr double kTimeEpsilon = 1e-9;

/// What a robot executes: a planned trajectory started at `base` (absolute time), or holding a
/// position at rest before its first successful plan. After the end of its trajectory a robot
/// holds the final position at rest.
class Motion {
 public:
  explicit Motion(const Vector3& hold) : hold_(hold) {}
  Motion(splines::PiecewiseBezier trajectory, double base)
      : trajectory_(std::move(trajectory)),
        base_(base),
        hold_(trajectory_.eval(trajectory_.duration())),
        speed_bound_(trajectory_.maxDerivativeNormBound(1)) {}

  [[nodiscard]] Vector3 position(double t) const {
    return trajectory_.empty() ? hold_ : trajectory_.eval(t - base_);
  }

  /// Derivatives 0..continuity at time t.
  [[nodiscard]] std::vector<Vector3> state(double t, int continuity) const {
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

  /// The executed trajectory re-based to start at t (empty before the first plan or after the end).
  [[nodiscard]] splines::PiecewiseBezier previous(double t) const {
    if (trajectory_.empty()) {
      return {};
    }
    return trajectory_.tail(std::max(0.0, t - base_));
  }

  [[nodiscard]] double speedBound() const { return speed_bound_; }

 private:
  splines::PiecewiseBezier trajectory_;
  double base_{0.0};
  Vector3 hold_{Vector3::Zero()};
  double speed_bound_{0.0};
};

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

RunResult simulateRun(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                      const scenario::PlannerFactory& factory, const RunOptions& options) {
  const core::Stopwatch wall;
  const std::size_t n = world.robots.size();
  const int continuity = scenario.robots.continuity;
  const double period = scenario.replanning_period;
  const double output_period =
      scenario.simulation.output_period > 0.0 ? scenario.simulation.output_period : period;
  const auto max_iterations =
      static_cast<std::size_t>(std::floor(scenario.duration / period + kTimeEpsilon));

  RunResult result;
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

  std::vector<std::unique_ptr<planning::Planner>> planners;
  std::vector<Motion> motions;
  std::vector<metrics::RobotBody> bodies;
  planners.reserve(n);
  motions.reserve(n);
  for (const scenario::RobotSetup& robot : world.robots) {
    planners.push_back(factory(robot.task));
    motions.emplace_back(robot.start);
    bodies.push_back(metrics::RobotBody{robot.task.shape, robot.goal});
    if (options.record_trajectories) {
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

  metrics::MetricsRecorder recorder(bodies, world.obstacles.get(), scenario.metrics);
  std::vector<std::size_t> iterations(n, 0);
  std::vector<std::size_t> failures(n, 0);
  std::vector<std::size_t> fallbacks(n, 0);
  std::vector<double> planning_seconds(n, 0.0);
  std::map<std::string, std::size_t> status_counts;

  Points positions(n);
  auto positionsAt = [&](double t) {
    for (std::size_t i = 0; i < n; ++i) {
      positions[i] = motions[i].position(t);
    }
    return positions;
  };
  std::size_t next_output = 0;
  auto outputUntil = [&](double t_end, bool inclusive) {
    if (!options.record_trajectories) {
      return;
    }
    while (true) {
      const double t = static_cast<double>(next_output) * output_period;
      if (inclusive ? t > t_end + kTimeEpsilon : t >= t_end - kTimeEpsilon) {
        break;
      }
      positionsAt(t);
      for (std::size_t i = 0; i < n; ++i) {
        result.executed.push_back(TrajectorySample{static_cast<std::uint32_t>(i), t, positions[i]});
      }
      ++next_output;
    }
  };

  recorder.record(0.0, positionsAt(0.0));
  const core::StopCondition no_limit;
  std::size_t k = 0;
  double t = 0.0;
  while (true) {
    t = static_cast<double>(k) * period;
    if (recorder.allAtGoal()) {
      result.end_reason = "all_at_goal";
      break;
    }
    if (scenario.metrics.stop_when_settled && recorder.settled()) {
      result.end_reason = "settled";
      break;
    }
    if (k >= max_iterations) {
      result.end_reason = "duration";
      break;
    }

    // One snapshot for everyone: states and shapes at the start of the iteration.
    std::vector<std::vector<Vector3>> states(n);
    std::vector<planning::SensedRobot> sensed(n);
    for (std::size_t i = 0; i < n; ++i) {
      states[i] = motions[i].state(t, continuity);
      sensed[i].id = world.robots[i].task.id;
      sensed[i].position = states[i][0];
      sensed[i].shape = world.robots[i].task.shape.translated(states[i][0]);
    }
    std::vector<Motion> next = motions;
    for (std::size_t i = 0; i < n; ++i) {
      planning::Snapshot snapshot;
      snapshot.time = t;
      snapshot.state = states[i];
      snapshot.obstacles = world.obstacles.get();
      snapshot.previous = motions[i].previous(t);
      snapshot.robots.reserve(n - 1);
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) {
          snapshot.robots.push_back(sensed[j]);
        }
      }
      const core::StopCondition stop =
          scenario.simulation.planning_time_limit > 0.0
              ? core::StopCondition::after(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::duration<double>(scenario.simulation.planning_time_limit)))
              : no_limit;
      planning::PlanResult plan = planners[i]->plan(snapshot, stop);
      ++iterations[i];
      planning_seconds[i] += plan.total_seconds;
      result.planning.call_seconds.push_back(plan.total_seconds);
      for (const planning::StageTiming& stage : plan.stages) {
        addStage(result.planning.stages, stage);
      }
      ++status_counts[planning::toString(plan.status)];
      if (plan.ok() && plan.fallback) {
        ++failures[i];
        ++fallbacks[i];
        result.failures.push_back(PlanFailure{static_cast<std::uint32_t>(i), t, "fallback",
                                              plan.message});
        next[i] = Motion(std::move(plan.trajectory), t);
      } else if (plan.ok()) {
        next[i] = Motion(std::move(plan.trajectory), t);
      } else {
        ++failures[i];
        result.failures.push_back(PlanFailure{static_cast<std::uint32_t>(i), t,
                                              planning::toString(plan.status),
                                              std::move(plan.message)});
      }
    }
    motions = std::move(next);

    // Execute one period perfectly, sampling collisions densely enough.
    const double t_next = static_cast<double>(k + 1) * period;
    outputUntil(t_next, false);
    double v_max = 0.0;
    for (const Motion& m : motions) {
      v_max = std::max(v_max, m.speedBound());
    }
    const double wanted = std::ceil(v_max * period / scenario.simulation.collision_sample_distance);
    const auto substeps = static_cast<std::size_t>(
        std::clamp(std::isfinite(wanted) ? wanted : 1e18, 1.0,
                   static_cast<double>(scenario.simulation.max_samples_per_period)));
    for (std::size_t j = 1; j <= substeps; ++j) {
      const double tj = j == substeps
                            ? t_next
                            : t + period * static_cast<double>(j) / static_cast<double>(substeps);
      recorder.record(tj, positionsAt(tj));
    }
    ++k;
    if (options.progress) {
      options.progress(t_next);
    }
  }
  result.end_time_s = t;
  result.iterations = k;
  outputUntil(t, true);
  if (options.record_trajectories &&
      (next_output == 0 ||
       static_cast<double>(next_output - 1) * output_period < t - kTimeEpsilon)) {
    positionsAt(t);
    for (std::size_t i = 0; i < n; ++i) {
      result.executed.push_back(TrajectorySample{static_cast<std::uint32_t>(i), t, positions[i]});
    }
  }

  result.robots = recorder.outcomes();
  for (std::size_t i = 0; i < n; ++i) {
    result.robots[i].id = world.robots[i].task.id;
    result.robots[i].planning_iterations = iterations[i];
    result.robots[i].planning_failures = failures[i];
    result.robots[i].planning_fallbacks = fallbacks[i];
    result.robots[i].planning_seconds = planning_seconds[i];
    result.robots[i].desired_fallback = world.robots[i].desired_fallback;
  }
  result.planning.status_counts.assign(status_counts.begin(), status_counts.end());
  result.wall_time_s = wall.elapsedS();
  return result;
}

RunResult simulateRun(const scenario::Scenario& scenario, std::uint64_t seed,
                      const scenario::PlannerFactory& factory, const RunOptions& options) {
  const core::Stopwatch wall;
  const scenario::RunSetup world = scenario::drawRun(scenario, seed);
  RunResult result = simulateRun(scenario, world, factory, options);
  result.wall_time_s = wall.elapsedS();
  return result;
}

}  // namespace mrnav::lab
