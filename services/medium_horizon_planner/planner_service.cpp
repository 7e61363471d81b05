#include "medium_horizon_planner/planner_service.hpp"

#include "core/config.hpp"
#include "dds/behavior_conversions.hpp"
#include "dds/topics.hpp"
#include "planning/sensed_obstacles.hpp"
#include "planning/teammate_inflation.hpp"
#include "scenario/planner_setup.hpp"
#include "service_kit/dsht_guard.hpp"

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

/// A participant on the radio profile when it differs from the on-board one.
std::unique_ptr<dds::Participant> radioParticipant(const service_kit::ServiceContext& context) {
  const std::string& radio = context.options.radio_profile;
  if (radio.empty() || radio == context.options.participant_profile) {
    return nullptr;
  }
  dds::ParticipantOptions options = context.participantOptions();
  options.name += "/radio";
  return std::make_unique<dds::Participant>(radio, options);
}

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
      radio_(radioParticipant(context)),
      lifecycle_(participant_, context.spec.name, robot_),
      clock_(context.makeClock(participant_)),
      odometry_reader_(participant_, dds::topics::kOdometry, dds::qos::kStateReader, context.validation()),
      teammate_reader_(participant_, dds::topics::kTeammateShapesStates, dds::qos::kStateReader,
                       context.validation()),
      trajectory_writer_(participant_, dds::topics::kReferenceTrajectory, dds::qos::kTrajectoryWriter,
                         context.trace),
      signal_writer_(radio_ ? *radio_ : participant_, dds::topics::kPlanningSignals, dds::qos::kSignalWriter),
      signal_reader_(radio_ ? *radio_ : participant_, dds::topics::kPlanningSignals, dds::qos::kSignalReader,
                     context.validation()),
      obstacle_input_(planning::plannerEntry(scenario_.planner.name).dynamic_obstacles),
      planner_(scenario::plannerFactory(scenario_)(setup_.task)) {
  const planning::PlannerEntry& entry = planning::plannerEntry(scenario_.planner.name);
  if (context.config.stack.world.dynamic_obstacles.count > 0) {
    obstacle_reader_.emplace(participant_, dds::topics::kDynamicObstacles, dds::qos::kStateReader,
                             context.validation());
    if (obstacle_input_ == planning::DynamicObstacleInput::kPredicted) {
      prediction_reader_.emplace(participant_, dds::topics::kPredictions, dds::qos::kStateReader,
                                 context.validation());
    }
    spdlog::info("dynamic obstacles: {} sensed {}{}", context.config.stack.world.dynamic_obstacles.count,
                 obstacle_input_ == planning::DynamicObstacleInput::kPredicted      ? "with predictions"
                 : obstacle_input_ == planning::DynamicObstacleInput::kCurrentState ? "by current state"
                                                                                    : "as robots",
                 prediction_reader_ ? ", prediction timeout " + std::to_string(config_.prediction_timeout_s) + " s"
                                    : std::string());
  }
  if (entry.dsht_separator) {
    // The frames are the world's publication stamps of teammate shapes, so both robots of a pair
    // sample the same instants (docs/deploy.md, "DSHT in the stack").
    planning::dsht::DshtConfig dsht = scenario_.simulation.dsht.toDshtConfig(*entry.dsht_separator);
    frames_.emplace(robot_, 1.0 / context.config.stack.world.odometry_period_s, dsht.detection_rate);
    dsht.detection_rate = frames_->rate();
    dsht_.emplace(robot_, dsht, 0.0);
    spdlog::info("DSHT: separator {}, detection rate {:.1f} Hz (every {} world publications), capacity {} per "
                 "teammate, U {} s",
                 planning::dsht::toString(dsht.separator), dsht.detection_rate, frames_->stride(),
                 dsht.capacity_per_teammate,
                 dsht.max_success_interval);
  }
  spdlog::info("config loaded: planner {} {}", planner_->name(),
               oneLine(YAML::Dump(scenario::describePlannerConfig(scenario_, scenario_.planner.name))));
  spdlog::info("robot {}: start [{:.3f}, {:.3f}, {:.3f}], goal [{:.3f}, {:.3f}, {:.3f}], desired duration {:.2f} s, "
               "{} static obstacle boxes from the scenario map (in-process: no map_server yet)",
               robot_.value, setup_.start.x(), setup_.start.y(), setup_.start.z(), setup_.goal.x(), setup_.goal.y(),
               setup_.goal.z(), setup_.task.desired.duration(), world_.obstacles->boxes().size());
  if (radio_) {
    spdlog::info("radio participant '{}'{} carries {}", radio_->profile(),
                 radio_->impaired() ? " (impaired link)" : "", dds::topics::kPlanningSignals);
  }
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
  std::vector<dds::TeammateShapeStateSample> samples = teammate_reader_.take();
  if (frames_) {
    for (const dds::TeammateShapeStateSample& s : samples) {
      frames_->add(s.header.stamp_s, s.header.robot_id, s.position, s.shape.translated(s.position));
    }
  }
  service_kit::keepNewest(teammates_, std::move(samples), robot_);
  for (const dds::PlanningSignalSample& signal : signal_reader_.take()) {
    if (!dsht_ || signal.header.robot_id == robot_) {
      continue;
    }
    const planning::dsht::SignalOutcome outcome =
        dsht_->onSuccessSignal({signal.header.robot_id, signal.planning_start_s});
    if (outcome != planning::dsht::SignalOutcome::kRejected) {
      ++stats_.signals_received;
    }
  }
  if (dsht_) {
    frames_->feed(*dsht_);
  }
  if (obstacle_reader_) {
    for (dds::DynamicObstaclesSample& o : obstacle_reader_->take()) {
      if (!obstacles_ || o.header.stamp_s >= obstacles_->header.stamp_s) {
        obstacles_ = std::move(o);
      }
    }
    monitor_.observe(*obstacle_reader_);
  }
  if (prediction_reader_) {
    for (dds::BehaviorPredictionsSample& p : prediction_reader_->take()) {
      if (p.header.robot_id == robot_ && (!predictions_ || p.header.stamp_s >= predictions_->header.stamp_s)) {
        predictions_ = std::move(p);
      }
    }
    monitor_.observe(*prediction_reader_);
  }
  monitor_.observe(odometry_reader_);
  monitor_.observe(teammate_reader_);
  monitor_.observe(signal_reader_);
  monitor_.observe(trajectory_writer_.writer());
}

std::vector<planning::SensedRobot> PlannerService::sensedTeammates(double at_s, const Vector3& ego) const {
  const std::vector<double>& limits = setup_.task.max_derivative;
  planning::InflationConfig inflation;
  inflation.planning_lag_s = config_.planning_lag_s;
  inflation.teammate_timeout_s = config_.teammate_timeout_s;
  inflation.max_speed = limits.empty() ? std::numeric_limits<double>::infinity() : limits[0];
  inflation.max_acceleration = limits.size() > 1 ? limits[1] : std::numeric_limits<double>::infinity();
  std::vector<planning::TeammateState> states;
  for (const auto& [id, s] : teammates_) {
    states.push_back({s.header.robot_id, s.header.stamp_s, s.shape, s.position, s.velocity});
  }
  return planning::inflateTeammates(states, at_s, ego, setup_.task.shape, inflation);
}

void PlannerService::addDynamicObstacles(double start_s, planning::Snapshot& snapshot) {
  if (!obstacles_) {
    return;
  }
  stats_.max_obstacle_age_s = std::max(stats_.max_obstacle_age_s, start_s - obstacles_->header.stamp_s);
  std::vector<planning::SensedObstacleState> sensed;
  sensed.reserve(obstacles_->obstacles.size());
  for (const dds::ObstacleShapeState& o : obstacles_->obstacles) {
    sensed.push_back({o.obstacle_id, o.shape, o.position, o.velocity});
  }
  std::map<std::uint32_t, const dds::ObstaclePrediction*> fresh;
  if (obstacle_input_ == planning::DynamicObstacleInput::kPredicted) {
    if (!predictions_) {
      ++stats_.missing_predictions;
    } else if (start_s - predictions_->header.stamp_s > config_.prediction_timeout_s) {
      ++stats_.stale_predictions;
      if (stale_log_.allow()) {
        spdlog::warn("t = {:.3f} s: newest behaviour predictions (t = {:.3f} s) older than {:.3f} s: dropped; {} "
                     "similar warnings suppressed",
                     start_s, predictions_->header.stamp_s, config_.prediction_timeout_s, stale_log_.heldBack());
      }
    } else {
      stats_.max_prediction_age_s =
          std::max(stats_.max_prediction_age_s, start_s - predictions_->header.stamp_s);
      for (const dds::ObstaclePrediction& p : predictions_->predictions) {
        fresh[p.obstacle_id] = &p;
      }
    }
  }
  planning::addSensedObstacles(
      obstacle_input_, sensed,
      [this, &fresh](std::uint32_t id) -> std::vector<planning::BehaviorHypothesis> {
        const auto it = fresh.find(id);
        if (it == fresh.end()) {
          return {};
        }
        try {
          return dds::toHypotheses(*it->second);
        } catch (const std::invalid_argument& e) {
          ++stats_.rejected_predictions;
          if (stale_log_.allow()) {
            spdlog::warn("prediction of obstacle {} refused: {}; {} similar warnings suppressed", id, e.what(),
                         stale_log_.heldBack());
          }
          return {};
        }
      },
      snapshot);
}

void PlannerService::releaseSignals(double now_s) {
  auto it = pending_signals_.begin();
  while (it != pending_signals_.end() && it->activation_s <= now_s) {
    const planning::dsht::OwnSuccess own = dsht_->onOwnPlanSuccess(it->stamp_s, it->activation_s);
    if (own.bound_violated) {
      ++stats_.bound_violations;
    }
    if (own.accepted && writeSignal(now_s, own.signal.stamp, it->iteration)) {
      ++stats_.signals_sent;
      signalled_ = true;
      signalled_iteration_ = it->iteration;
    }
    it = pending_signals_.erase(it);
  }
}

void PlannerService::repeatSignal(double now_s) {
  if (!std::exchange(signalled_, false) && scenario_.simulation.dsht.repeat_signals) {
    if (const std::optional<planning::dsht::SuccessSignal> current = dsht_->currentSignal()) {
      if (writeSignal(now_s, current->stamp, signalled_iteration_)) {
        ++stats_.signals_repeated;
      }
    }
  }
}

bool PlannerService::writeSignal(double now_s, double planning_start_s, std::uint64_t iteration) {
  dds::PlanningSignalSample signal;
  signal.header.stamp_s = now_s;
  signal.header.time_source = clock_->source();
  signal.header.robot_id = robot_;
  signal.planning_start_s = planning_start_s;
  signal.iteration = iteration;
  return signal_writer_.write(std::move(signal));
}

void PlannerService::planOnce(double start_s) {
  const double activation = start_s + config_.planning_lag_s;
  const int continuity = setup_.task.continuity;
  planning::ProjectedState projected = history_.project(
      planning::MeasuredState{odometry_->header.stamp_s, odometry_->position, odometry_->velocity}, activation,
      continuity, config_.projection_tolerance_m);
  ++stats_.projections[toString(projected.projection)];

  planning::Snapshot snapshot;
  snapshot.time = activation;
  snapshot.state = std::move(projected.state);
  snapshot.robots = sensedTeammates(activation, snapshot.state.front());
  snapshot.obstacles = world_.obstacles.get();
  snapshot.previous = std::move(projected.previous);
  addDynamicObstacles(start_s, snapshot);
  double information_time = 0.0;
  if (dsht_) {
    planning::dsht::ActiveSet active = dsht_->activeSet(start_s);
    if (!service_kit::mayPlanWith(active, *dsht_, scenario_.robotCount())) {
      // Sec. 5.5 / docs/dsht.md "Holding": keep executing the current plan (and, restarted
      // mid-run, until every teammate is sensed: docs/faults.md).
      ++stats_.dsht_holds;
      if (failure_log_.allow()) {
        std::string on;
        for (const RobotId id : active.holding_on) {
          on += (on.empty() ? "" : ", ") + std::to_string(id.value);
        }
        spdlog::warn("t = {:.3f} s: DSHT hold ({} of {} teammates sensed; waiting for a signal of: {}); {} similar "
                     "warnings suppressed",
                     start_s, dsht_->teammates().size(), scenario_.robotCount() - 1, on.empty() ? "-" : on,
                     failure_log_.heldBack());
      }
      return;
    }
    information_time = active.information_time;
    for (const planning::dsht::TeammatePlane& c : active.constraints) {
      snapshot.teammate_constraints.push_back({c.teammate, c.plane});
    }
  }
  const core::StopCondition stop = core::StopCondition::afterSeconds(scenario_.simulation.planning_time_limit);
  const std::uint64_t iteration = stats_.iterations++;
  planning::PlanResult result;
  try {
    result = planner_->plan(snapshot, stop);
  } catch (const std::exception& e) {
    // Conventions "Errors": caught once per request; the robot keeps its current plan.
    result.status = planning::PlanStatus::kOptimizationFailed;
    result.message = std::string("planner threw: ") + e.what();
    ++stats_.exceptions;
    spdlog::error("iteration {} at t = {:.3f} s: {}", iteration, start_s, result.message);
  }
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
  planning::TimedTrajectory timed{activation, iteration, std::move(result.trajectory), 0.0};
  history_.add(std::move(timed));
  if (dsht_) {
    pending_signals_.push_back({information_time, activation, iteration});
  } else {
    // Without DSHTs the signal only reports the success (recorded, not used by the planners).
    dds::PlanningSignalSample signal;
    signal.header.stamp_s = finished;
    signal.header.time_source = clock_->source();
    signal.header.robot_id = robot_;
    signal.planning_start_s = start_s;
    signal.iteration = iteration;
    if (signal_writer_.write(std::move(signal))) {
      ++stats_.signals_sent;
    }
  }
}

nlohmann::json PlannerService::radioStatistics() const {
  const dds::Participant& radio = radio_ ? *radio_ : participant_;
  const dds::LinkStatistics l = radio.linkStatistics();
  return {{"profile", radio.profile()},   {"impaired", radio.impaired()}, {"datagrams", l.datagrams},
          {"dropped", l.dropped},         {"delayed", l.delayed},         {"sent", l.sent},
          {"delay_sum_s", l.delay_sum_s}, {"overflow", l.overflow}};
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
                         {"rejected_samples", monitor_.rejectedTotal()},
                         {"radio", radioStatistics()},
                         {"dsht_holds", stats_.dsht_holds},
                         {"dsht_gaps", dsht_ ? dsht_->stats().gaps : 0},
                         {"dsht_capacity_resets", dsht_ ? dsht_->stats().capacity_resets : 0},
                         {"dsht_bound_violations", stats_.bound_violations},
                         {"planner_exceptions", stats_.exceptions},
                         {"signals_sent", stats_.signals_sent},
                         {"signals_repeated", stats_.signals_repeated},
                         {"signals_received", stats_.signals_received},
                         {"stale_predictions", stats_.stale_predictions},
                         {"missing_predictions", stats_.missing_predictions},
                         {"rejected_predictions", stats_.rejected_predictions},
                         {"max_obstacle_age_s", stats_.max_obstacle_age_s},
                         {"max_prediction_age_s", stats_.max_prediction_age_s}};
  return j.dump();
}

int PlannerService::run() {
  // Sec. 5.6.5: with simulation.asynchrony on, each robot plans with its own period and phase,
  // drawn from the run seed exactly as in the lab (scenario::drawPlanningSchedule).
  const scenario::PlanningSchedule schedule = scenario::drawPlanningSchedule(scenario_, context_.seed());
  const double period = schedule.period.at(robot_.value);
  const double phase = schedule.phase.at(robot_.value);
  lifecycle_.report(dds::LifecycleState::kRunning, "planning every " + std::to_string(period) + " s from " +
                                                       std::to_string(phase) + " s on the " +
                                                       toString(context_.options.clock) + " clock");
  spdlog::info("planning schedule: period {:.3f} s, phase {:.3f} s", period, phase);
  std::int64_t k = 0;
  bool waiting_logged = false;
  while (!context_.shutdown.requested()) {
    const double start = phase + double(k) * period;
    if (!clock_->waitUntil(start, kWaitSlice)) {
      receive();
      if (dsht_) {
        releaseSignals(clock_->now());
      }
      continue;
    }
    receive();
    if (dsht_) {
      releaseSignals(clock_->now());
      repeatSignal(clock_->now());
    }
    if (!odometry_) {
      if (!waiting_logged) {
        spdlog::info("waiting for own odometry before planning");
        waiting_logged = true;
      }
      context_.shutdown.waitFor(std::chrono::milliseconds(20));
      k = std::max<std::int64_t>(k, static_cast<std::int64_t>(std::floor((clock_->now() - phase) / period)));
      continue;
    }
    planOnce(start);
    k = std::max<std::int64_t>(k + 1,
                               static_cast<std::int64_t>(std::ceil((clock_->now() - phase) / period - 1e-9)));
  }
  lifecycle_.report(dds::LifecycleState::kStopping, "signal " + std::to_string(context_.shutdown.signalNumber()));
  spdlog::info("planning: {} iterations, {} failures ({} late), {} fallback plans, {:.3f} s planning",
               stats_.iterations, stats_.failures, stats_.late, stats_.fallbacks, stats_.planning_s);
  lifecycle_.report(dds::LifecycleState::kStopped, statisticsDetail());
  // Give the reliable lifecycle sample time to reach the recorder before the participant goes;
  // on an impaired link its repair may take several heartbeat rounds.
  const bool impaired = participant_.impaired() || (radio_ && radio_->impaired());
  std::this_thread::sleep_for(impaired ? std::chrono::seconds(3) : std::chrono::seconds(1));
  return service_kit::kExitOk;
}

}  // namespace mrnav::mhp
