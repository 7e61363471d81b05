#include "lab/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/stop_condition.hpp"
#include "lab/async_simulation.hpp"
#include "lab/obstacle_world.hpp"
#include "lab/run_support.hpp"
#include "map/obstacle_map.hpp"
#include "planning/registry.hpp"

namespace mrnav::lab {
namespace {

using detail::kTimeEpsilon;
using detail::Motion;

/// The synchronized simulation (Sec. 4.6): everyone plans from one snapshot at k * period.
RunResult simulateSynchronizedRun(const scenario::Scenario& scenario,
                                  const scenario::RunSetup& world,
                                  const scenario::PlannerFactory& factory,
                                  const RunOptions& options,
                                  planning::DynamicObstacleInput obstacle_input) {
  const core::Stopwatch wall;
  const std::size_t n = world.robots.size();
  const int continuity = scenario.robots.continuity;
  const double period = scenario.replanning_period;
  const double output_period =
      scenario.simulation.output_period > 0.0 ? scenario.simulation.output_period : period;
  const auto max_iterations =
      static_cast<std::size_t>(std::floor(scenario.duration / period + kTimeEpsilon));

  RunResult result;
  detail::recordWorld(world, options, result);

  detail::Team team(world, factory);
  std::vector<std::unique_ptr<planning::Planner>>& planners = team.planners;
  std::vector<Motion>& motions = team.motions;
  const std::vector<metrics::RobotBody>& bodies = team.bodies;

  metrics::MetricsRecorder recorder(bodies, world.obstacles.get(), scenario.metrics);
  RunObserver* const observer = options.observer;
  if (observer != nullptr) {
    observer->started(world);
  }
  detail::PlanBook book(n);
  detail::ObstacleWorld obstacle_world(scenario, world, obstacle_input, detail::predictorConfig(scenario));
  result.dynamic_obstacles = obstacle_world.swarm().size();

  const std::function<const Points&(double)> positionsAt = [&team](double t) -> const Points& {
    return team.positionsAt(t);
  };
  detail::TrajectoryOutput output(options.record_trajectories, output_period, n);

  const std::function<const Points&(double)> velocitiesAt = [&team](double t) -> const Points& {
    return team.velocitiesAt(t);
  };
  obstacle_world.advanceTo(0.0, positionsAt(0.0), velocitiesAt(0.0));
  recorder.record(0.0, positionsAt(0.0), obstacle_world.trueBoxes());
  if (observer != nullptr) {
    observer->sampled(0.0, positionsAt(0.0), recorder);
  }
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
      snapshot.obstacles = obstacle_world.plannerMap();
      snapshot.previous = motions[i].previous(t);
      snapshot.robots.reserve(n - 1);
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) {
          snapshot.robots.push_back(sensed[j]);
        }
      }
      obstacle_world.sense(i, snapshot);
      const core::StopCondition stop =
          core::StopCondition::afterSeconds(scenario.simulation.planning_time_limit);
      planning::PlanResult plan = planners[i]->plan(snapshot, stop);
      if (observer != nullptr) {
        observer->planned(static_cast<std::uint32_t>(i), t, plan);
      }
      if (book.record(result, i, t, plan)) {
        next[i] = Motion(std::move(plan.trajectory), t);
      }
    }
    motions = std::move(next);

    // Execute one period perfectly, sampling collisions densely enough.
    const double t_next = static_cast<double>(k + 1) * period;
    output.until(t_next, false, positionsAt, result);
    double v_max = 0.0;
    for (const Motion& m : motions) {
      v_max = std::max(v_max, m.speedBound());
    }
    detail::sampleInterval(recorder, scenario.simulation, t, period, t_next, v_max, positionsAt, observer,
                           &obstacle_world, velocitiesAt);
    ++k;
    if (options.progress) {
      options.progress(t_next);
    }
  }
  result.end_time_s = t;
  result.iterations = k;
  output.finish(t, positionsAt, result);

  result.robots = recorder.outcomes();
  book.finish(result, world);
  result.collision_events = recorder.collisionEvents();
  result.predictor_observations = obstacle_world.observations();
  result.wall_time_s = wall.elapsedS();
  if (observer != nullptr) {
    observer->finished(result);
  }
  return result;
}

}  // namespace

RunResult simulateRun(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                      const scenario::PlannerFactory& factory, const RunOptions& options) {
  const planning::PlannerEntry* entry = planning::findPlanner(scenario.planner.name);
  const std::optional<planning::dsht::SeparatorKind> separator =
      entry != nullptr ? entry->dsht_separator : std::nullopt;
  const planning::DynamicObstacleInput obstacle_input =
      entry != nullptr ? entry->dynamic_obstacles : planning::DynamicObstacleInput::kAsRobots;
  if (scenario.simulation.asynchrony.enabled || separator) {
    return detail::simulateAsynchronousRun(scenario, world, factory, options, separator, obstacle_input);
  }
  return simulateSynchronizedRun(scenario, world, factory, options, obstacle_input);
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
