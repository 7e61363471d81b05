#include "medium_horizon_planner/planner_service.hpp"

#include "core/config.hpp"
#include "dds/topics.hpp"
#include "lab/planner_factory.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

namespace mrnav::mhp {
namespace {

constexpr auto kWaitSlice = std::chrono::milliseconds(100);

std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

PlannerService::PlannerService(service_kit::ServiceContext& context)
    : context_(context),
      scenario_(context.config.scenario),
      config_(context.config.stack.planner),
      robot_(context.robot()),
      world_(scenario::drawRun(scenario_, context.seed())),
      setup_(world_.robots.at(robot_.value)),
      participant_(context.options.participant_profile, context.participantOptions()),
      lifecycle_(participant_, context.spec.name, robot_),
      clock_(context.makeClock(participant_)),
      odometry_reader_(participant_, dds::topics::kOdometry, dds::qos::kStateReader, context.validation()),
      teammate_reader_(participant_, dds::topics::kTeammateShapesStates, dds::qos::kStateReader,
                       context.validation()),
      trajectory_writer_(participant_, dds::topics::kReferenceTrajectory, dds::qos::kTrajectoryWriter,
                         context.trace),
      signal_writer_(participant_, dds::topics::kPlanningSignals, dds::qos::kSignalWriter),
      planner_(lab::plannerFactory(scenario_)(setup_.task)) {
  spdlog::info("config loaded: planner {} {}", planner_->name(),
               oneLine(YAML::Dump(lab::describePlannerConfig(scenario_, scenario_.planner.name))));
  spdlog::info("robot {}: start [{:.3f}, {:.3f}, {:.3f}], goal [{:.3f}, {:.3f}, {:.3f}], desired duration {:.2f} s, "
               "{} static obstacle boxes from the scenario map (in-process: no map_server yet)",
               robot_.value, setup_.start.x(), setup_.start.y(), setup_.start.z(), setup_.goal.x(), setup_.goal.y(),
               setup_.goal.z(), setup_.task.desired.duration(), world_.obstacles->boxes().size());
  spdlog::info("entities created: participant '{}' on domain {}{}, readers {} {} {}, writers {} {} {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               dds::topics::kClock, dds::topics::kOdometry, dds::topics::kTeammateShapesStates,
               dds::topics::kReferenceTrajectory, dds::topics::kPlanningSignals, dds::topics::kLifecycle);
  lifecycle_.report(dds::LifecycleState::kConfigured,
                    std::string("planner ") + planner_->name() + ", period " +
                        std::to_string(scenario_.replanning_period) + " s, lag " +
                        std::to_string(config_.planning_lag_s) + " s");
}

PlannerService::~PlannerService() = default;

void PlannerService::receive() {
  for (dds::OdometrySample& o : odometry_reader_.take()) {
    if (o.header.robot_id != robot_) {
      continue;
    }
    if (!odometry_ || o.header.stamp_s >= odometry_->header.stamp_s) {
      if (!odometry_) {
        spdlog::info("first own odometry at t = {:.3f} s", o.header.stamp_s);
      }
      odometry_ = std::move(o);
    }
  }
  service_kit::keepNewest(teammates_, teammate_reader_.take(), robot_);
  monitor_.observe(odometry_reader_);
  monitor_.observe(teammate_reader_);
  monitor_.observe(trajectory_writer_.writer());
}

std::vector<planning::SensedRobot> PlannerService::sensedTeammates(double at_s, const Vector3& ego) const {
  const std::vector<double>& limits = setup_.task.max_derivative;
  const double v_max = limits.empty() ? std::numeric_limits<double>::infinity() : limits[0];
  const double a_max = limits.size() > 1 ? limits[1] : std::numeric_limits<double>::infinity();
  std::vector<planning::SensedRobot> out;
  for (const auto& [id, s] : teammates_) {
    const double age = at_s - s.header.stamp_s;
    if (age > config_.teammate_timeout_s) {
      continue;
    }
    // RLSS assumes synchronous planning (Sec. 4.4): grow the teammate by how far it can move
    // between its state and this plan's start under the team's dynamic limits, but by at most
    // half the gap to the ego robot, so that both robots of a pair keep disjoint room (as
    // buffered Voronoi cells do) instead of failing to plan once they are close.
    const double horizon = std::max(age, config_.planning_lag_s);
    const double reach = std::min(v_max, s.velocity.norm() + a_max * horizon) * horizon;
    const geometry::AlignedBox occupied = s.shape.translated(s.position);
    const double gap = occupied.distance(setup_.task.shape.translated(ego));
    planning::SensedRobot r;
    r.id = s.header.robot_id;
    r.position = s.position;
    r.shape = occupied.inflated(std::min(std::isfinite(reach) ? reach : 0.0, 0.5 * gap));
    out.push_back(r);
  }
  return out;
}

void PlannerService::planOnce(double start_s) {
  const double activation = start_s + config_.planning_lag_s;
  const int continuity = setup_.task.continuity;
  ProjectedState projected =
      history_.project(*odometry_, activation, continuity, config_.projection_tolerance_m);
  ++stats_.projections[toString(projected.projection)];

  planning::Snapshot snapshot;
  snapshot.time = activation;
  snapshot.state = std::move(projected.state);
  snapshot.robots = sensedTeammates(activation, snapshot.state.front());
  snapshot.obstacles = world_.obstacles.get();
  snapshot.previous = std::move(projected.previous);
  const double limit = scenario_.simulation.planning_time_limit;
  const core::StopCondition stop =
      limit > 0.0 ? core::StopCondition::after(std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::duration<double>(limit)))
                  : core::StopCondition();
  const std::uint64_t iteration = stats_.iterations++;
  planning::PlanResult result = planner_->plan(snapshot, stop);
  stats_.planning_s += result.total_seconds;
  stats_.call_ms.push_back(1e3 * result.total_seconds);
  ++stats_.statuses[planning::toString(result.status)];
  for (const planning::StageTiming& st : result.stages) {
    auto& [calls, seconds] = stats_.stages[st.stage];
    ++calls;
    seconds += st.seconds;
  }
  const double finished = clock_->now();
  if (!result.ok()) {
    ++stats_.failures;
    if (failure_log_.allow()) {
      spdlog::warn("iteration {} at t = {:.3f} s: {} ({}); {} similar warnings suppressed", iteration, start_s,
                   planning::toString(result.status), result.message, failure_log_.heldBack());
    }
    return;
  }
  if (result.fallback) {
    ++stats_.fallbacks;
    if (failure_log_.allow()) {
      spdlog::warn("iteration {} at t = {:.3f} s: executing the fallback plan: {}; {} similar warnings "
                   "suppressed",
                   iteration, start_s, result.message, failure_log_.heldBack());
    }
  }
  if (finished > activation) {
    ++stats_.failures;
    ++stats_.late;
    if (failure_log_.allow()) {
      spdlog::warn("iteration {}: plan finished at t = {:.3f} s after its activation {:.3f} s: dropped "
                   "(App. C.5.2); {} similar warnings suppressed",
                   iteration, finished, activation, failure_log_.heldBack());
    }
    return;
  }
  dds::TrajectorySample out;
  out.header.stamp_s = finished;
  out.header.time_source = clock_->source();
  out.header.robot_id = robot_;
  out.activation_time_s = activation;
  out.plan_id = iteration;
  out.trajectory = result.trajectory;
  if (!trajectory_writer_.write(std::move(out))) {
    spdlog::warn("iteration {}: trajectory refused by Fast DDS", iteration);
  }
  service_kit::TimedTrajectory timed{activation, iteration, std::move(result.trajectory), 0.0};
  history_.add(std::move(timed));
  dds::PlanningSignalSample signal;
  signal.header.stamp_s = finished;
  signal.header.time_source = clock_->source();
  signal.header.robot_id = robot_;
  signal.planning_start_s = start_s;
  signal.iteration = iteration;
  signal_writer_.write(std::move(signal));
}

std::string PlannerService::statisticsDetail() const {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& [name, cs] : stats_.stages) {
    stages.push_back({{"stage", name}, {"calls", cs.first}, {"total_s", cs.second}});
  }
  nlohmann::json calls = nlohmann::json::array();
  for (double ms : stats_.call_ms) {
    calls.push_back(std::round(ms * 100.0) / 100.0);
  }
  const nlohmann::json j{{"planning_iterations", stats_.iterations},
                         {"planning_failures", stats_.failures},
                         {"late_plans", stats_.late},
                         {"fallback_plans", stats_.fallbacks},
                         {"planning_seconds", stats_.planning_s},
                         {"status_counts", stats_.statuses},
                         {"projections", stats_.projections},
                         {"stages", stages},
                         {"call_ms", calls},
                         {"rejected_samples", monitor_.rejectedTotal()}};
  return j.dump();
}

int PlannerService::run() {
  lifecycle_.report(dds::LifecycleState::kRunning, "planning every " + std::to_string(scenario_.replanning_period) +
                                                       " s on the " + toString(context_.options.clock) + " clock");
  const double period = scenario_.replanning_period;
  std::int64_t k = 0;
  bool waiting_logged = false;
  while (!context_.shutdown.requested()) {
    const double start = double(k) * period;
    if (!clock_->waitUntil(start, kWaitSlice)) {
      receive();
      continue;
    }
    receive();
    if (!odometry_) {
      if (!waiting_logged) {
        spdlog::info("waiting for own odometry before planning");
        waiting_logged = true;
      }
      context_.shutdown.waitFor(std::chrono::milliseconds(20));
      k = std::max<std::int64_t>(k, static_cast<std::int64_t>(std::floor(clock_->now() / period)));
      continue;
    }
    planOnce(start);
    k = std::max<std::int64_t>(k + 1, static_cast<std::int64_t>(std::ceil(clock_->now() / period - 1e-9)));
  }
  lifecycle_.report(dds::LifecycleState::kStopping, "signal " + std::to_string(context_.shutdown.signalNumber()));
  spdlog::info("planning: {} iterations, {} failures ({} late), {} fallback plans, {:.3f} s planning",
               stats_.iterations, stats_.failures, stats_.late, stats_.fallbacks, stats_.planning_s);
  lifecycle_.report(dds::LifecycleState::kStopped, statisticsDetail());
  // Give the reliable lifecycle sample time to reach the recorder before the participant goes;
  // on an impaired link its repair may take several heartbeat rounds.
  std::this_thread::sleep_for(participant_.impaired() ? std::chrono::seconds(3) : std::chrono::seconds(1));
  return service_kit::kExitOk;
}

}  // namespace mrnav::mhp
