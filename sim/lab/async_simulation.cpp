#include "lab/async_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "comm/medium.hpp"
#include "core/stop_condition.hpp"
#include "lab/run_support.hpp"
#include "planning/dsht/hyperplane_trajectories.hpp"

namespace mrnav::lab::detail {
namespace {

/// Salt of the run seed for the lab's signal medium, so that it never disturbs the world drawn by
/// scenario::drawRun or the planning schedule (scenario::drawPlanningSchedule).
constexpr std::uint64_t kMediumSalt = 0xC0111;

/// A plan computed but not yet in effect.
struct PendingPlan {
  splines::PiecewiseBezier trajectory;
  double base{0.0};     ///< absolute time of the plan's local t = 0 [s]
  double effect{0.0};   ///< when the robot switches to it [s]
  double stamp{0.0};    ///< DSHT information time of its active set [s]
  bool signal{false};   ///< a nominal DSHT success: broadcast when it takes effect
};

}  // namespace

RunResult simulateAsynchronousRun(const scenario::Scenario& scenario,
                                  const scenario::RunSetup& world,
                                  const scenario::PlannerFactory& factory,
                                  const RunOptions& options,
                                  const std::optional<planning::dsht::SeparatorKind>& separator,
                                  planning::DynamicObstacleInput obstacle_input) {
  namespace dsht = planning::dsht;
  const core::Stopwatch wall;
  const std::size_t n = world.robots.size();
  const int continuity = scenario.robots.continuity;
  const scenario::AsynchronyConfig& async = scenario.simulation.asynchrony;
  const double output_period = scenario.simulation.output_period > 0.0
                                   ? scenario.simulation.output_period
                                   : scenario.replanning_period;

  RunResult result;
  detail::recordWorld(world, options, result);

  detail::Team team(scenario, world, factory);
  std::vector<std::unique_ptr<planning::Planner>>& planners = team.planners;
  std::vector<Motion>& motions = team.motions;
  const std::vector<metrics::RobotBody>& bodies = team.bodies;

  // Planning schedule: robot i plans at phase_i + k period_i; a plan started at t takes effect
  // at t + d (asynchrony off: the synchronized schedule with d = 0).
  const scenario::PlanningSchedule schedule = scenario::drawPlanningSchedule(scenario, world.seed);
  const std::vector<double>& periods = schedule.period;
  const std::vector<double>& phases = schedule.phase;
  const double duration_d = async.enabled ? async.planning_duration : 0.0;
  std::vector<std::size_t> starts(n, 0);
  const auto nextStart = [&](std::size_t i) {
    return phases[i] + static_cast<double>(starts[i]) * periods[i];
  };
  std::vector<std::optional<PendingPlan>> pending(n);

  // DSHT bookkeeping and the signal medium.
  std::vector<dsht::HyperplaneTrajectories> books;
  if (separator) {
    const dsht::DshtConfig config = scenario.simulation.dsht.toDshtConfig(*separator);
    books.reserve(n);
    for (const scenario::RobotSetup& robot : world.robots) {
      books.emplace_back(robot.task.id, config, 0.0);
    }
    result.dsht.used = true;
  }
  comm::SimulatedBroadcast<dsht::SuccessSignal> medium(
      n, scenario.simulation.communication.drop_probability,
      scenario.simulation.communication.mean_delay, comm::mixSeed(world.seed, kMediumSalt));
  std::vector<comm::SimulatedBroadcast<dsht::SuccessSignal>::Delivery> deliveries;
  const double frame_rate = scenario.simulation.dsht.detection_rate;

  metrics::MetricsRecorder recorder(bodies, world.obstacles.get(), scenario.metrics);
  detail::PlanBook plan_book(n);
  detail::ObstacleWorld obstacle_world(scenario, world, obstacle_input, predictorConfig(scenario));
  result.dynamic_obstacles = obstacle_world.swarm().size();
  const std::function<const Points&(double)> velocitiesAt = [&team](double t) -> const Points& {
    return team.velocitiesAt(t);
  };
  const std::function<const Points&(double)> positionsAt = [&team](double t) -> const Points& {
    return team.positionsAt(t);
  };
  detail::TrajectoryOutput output(options.record_trajectories, output_period, n);
  const auto shapeAt = [&](std::size_t i, double t) {
    return world.robots[i].task.shape.translated(team.position(i, t));
  };

  // A pending plan takes effect: the robot switches to it and a DSHT success is broadcast.
  std::vector<bool> signalled(n, false);  // broadcast since the robot's last planning start
  const auto takeEffect = [&](std::size_t i, double t) {
    PendingPlan& p = *pending[i];
    motions[i] = Motion(std::move(p.trajectory), p.base);
    if (separator && p.signal) {
      const dsht::OwnSuccess own = books[i].onOwnPlanSuccess(p.stamp, t);
      if (own.accepted) {
        ++result.dsht.signals_broadcast;
        (void)medium.broadcast(t, i, own.signal);
        signalled[i] = true;
      }
    }
    pending[i].reset();
  };
  // docs/dsht.md "Repeated signals": a planning period without a new signal repeats the newest.
  const auto repeatSignal = [&](std::size_t i, double t) {
    if (separator && scenario.simulation.dsht.repeat_signals && !signalled[i]) {
      if (const std::optional<dsht::SuccessSignal> current = books[i].currentSignal()) {
        ++result.dsht.signals_repeated;
        (void)medium.broadcast(t, i, *current);
      }
    }
    signalled[i] = false;
  };

  dsht::ActiveSet active;
  std::int64_t frame = 0;
  std::size_t instants = 0;
  double t = 0.0;
  RunObserver* const observer = options.observer;
  if (observer != nullptr) {
    observer->started(world);
  }
  obstacle_world.advanceTo(0.0, positionsAt(0.0), velocitiesAt(0.0));
  recorder.record(0.0, positionsAt(0.0), obstacle_world.trueBoxes());
  if (observer != nullptr) {
    observer->sampled(0.0, positionsAt(0.0), recorder);
  }
  while (true) {
    // The next event: a detection frame, a planning start, a plan taking effect, a delivery
    // or the end of the run.
    double next = std::min(static_cast<double>(frame) / frame_rate, scenario.duration);
    for (std::size_t i = 0; i < n; ++i) {
      next = std::min(next, nextStart(i));
      if (pending[i]) {
        next = std::min(next, pending[i]->effect);
      }
    }
    next = std::min(next, medium.nextDue());
    if (next > t + kTimeEpsilon) {
      output.until(next, false, positionsAt, result);
      double v_max = 0.0;
      for (const Motion& m : motions) {
        v_max = std::max(v_max, m.speedBound());
      }
      detail::sampleInterval(recorder, scenario.simulation, t, next - t, next, v_max, positionsAt,
                             observer, &obstacle_world, velocitiesAt);
      t = next;
      if (options.progress) {
        options.progress(t);
      }
    }
    const double now = t + kTimeEpsilon;

    // Events at t, in this order: plans taking effect (and their signals), deliveries, the
    // detection frame, the end checks, planning starts (robots in id order).
    for (std::size_t i = 0; i < n; ++i) {
      if (pending[i] && pending[i]->effect <= now) {
        takeEffect(i, t);
      }
    }
    deliveries.clear();
    medium.deliverUntil(now, deliveries);
    for (const auto& d : deliveries) {
      if (separator) {
        (void)books[d.receiver].onSuccessSignal(d.message);
      }
    }
    if (static_cast<double>(frame) / frame_rate <= now) {
      const double frame_time = static_cast<double>(frame) / frame_rate;
      if (separator) {
        for (std::size_t i = 0; i < n; ++i) {
          const geometry::AlignedBox own = shapeAt(i, t);
          for (std::size_t j = 0; j < n; ++j) {
            if (j != i) {
              (void)books[i].addSample(frame_time, world.robots[j].task.id, own, shapeAt(j, t));
            }
          }
        }
      }
      ++frame;
      if (recorder.allAtGoal()) {
        result.end_reason = "all_at_goal";
        break;
      }
      if (scenario.metrics.stop_when_settled && recorder.settled()) {
        result.end_reason = "settled";
        break;
      }
    }
    if (t >= scenario.duration - kTimeEpsilon) {
      result.end_reason = "duration";
      break;
    }

    for (std::size_t i = 0; i < n; ++i) {
      if (nextStart(i) > now) {
        continue;
      }
      while (nextStart(i) <= now) {
        ++starts[i];
      }
      repeatSignal(i, t);
      if (pending[i]) {
        continue;  // still planning (a measured duration beyond the period): skip this start
      }
      ++instants;
      planning::Snapshot snapshot;
      double stamp = 0.0;
      if (separator) {
        books[i].activeSet(t, active);
        if (!active.ready()) {
          plan_book.hold(i);
          ++result.dsht.holds;
          continue;
        }
        stamp = active.information_time;
        snapshot.teammate_constraints.reserve(active.constraints.size());
        for (const dsht::TeammatePlane& c : active.constraints) {
          snapshot.teammate_constraints.push_back(planning::TeammateConstraint{c.teammate, c.plane});
        }
        ++result.dsht.active_sets;
        result.dsht.max_constraints =
            std::max(result.dsht.max_constraints, active.constraints.size());
        result.dsht.constraints_sum += static_cast<double>(active.constraints.size());
      }
      // Sensing at t; the plan starts from the state the robot reaches at t + d.
      const double t_plan = t + duration_d;
      snapshot.time = t_plan;
      planning::ProjectedState start = team.plannerState(i, t, t_plan, continuity);
      snapshot.state = std::move(start.state);
      snapshot.obstacles = obstacle_world.plannerMap();
      snapshot.previous = std::move(start.previous);
      snapshot.robots.reserve(n - 1);
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) {
          const Vector3 p = team.position(j, t);
          snapshot.robots.push_back(planning::SensedRobot{
              world.robots[j].task.id, world.robots[j].task.shape.translated(p), p});
        }
      }
      obstacle_world.sense(i, snapshot);
      const core::StopCondition stop =
          core::StopCondition::afterSeconds(scenario.simulation.planning_time_limit);
      planning::PlanResult plan = planners[i]->plan(snapshot, stop);
      if (observer != nullptr) {
        observer->planned(static_cast<std::uint32_t>(i), t, plan);
      }
      const bool nominal = plan.ok() && !plan.fallback;
      if (plan_book.record(result, i, t, plan)) {
        team.planned(i, plan.trajectory, t_plan);
        double effect = t_plan;
        if (async.enabled && async.measure_planning_duration) {
          effect = std::max(effect, t + plan.total_seconds);
        }
        pending[i] = PendingPlan{std::move(plan.trajectory), t_plan, effect, stamp, nominal};
        if (effect <= now) {
          takeEffect(i, t);
        }
      }
    }
  }
  result.end_time_s = t;
  result.iterations = instants;
  output.finish(t, positionsAt, result);

  result.robots = recorder.outcomes();
  plan_book.finish(result, world);
  team.finish(result);
  result.dsht.signals_dropped = medium.stats().dropped;
  result.dsht.signal_deliveries = medium.stats().deliveries;
  for (const dsht::HyperplaneTrajectories& b : books) {
    result.dsht.gaps += b.stats().gaps;
    result.dsht.capacity_resets += b.stats().capacity_resets;
    result.dsht.bound_violations += b.stats().own_bound_violations;
    result.dsht.signals_stale += b.stats().signals_stale;
  }
  result.collision_events = recorder.collisionEvents();
  result.predictor_observations = obstacle_world.observations();
  result.wall_time_s = wall.elapsedS();
  if (observer != nullptr) {
    observer->finished(result);
  }
  return result;
}

}  // namespace mrnav::lab::detail
