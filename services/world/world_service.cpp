#include "world/world_service.hpp"

#include "dds/topics.hpp"
#include "dynamics/checkpoint.hpp"
#include "dynamics/make_dynamics.hpp"
#include "service_kit/start_check.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <thread>
#include <utility>

namespace mrnav::world {
namespace {

constexpr double kTimeEpsilon = 1e-9;

using SteadyClock = std::chrono::steady_clock;

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

std::vector<metrics::RobotBody> bodies(const scenario::RunSetup& run) {
  std::vector<metrics::RobotBody> out;
  for (const scenario::RobotSetup& r : run.robots) {
    out.push_back(metrics::RobotBody{r.task.shape, r.goal});
  }
  return out;
}

const char* trajectoryTopic(const std::string& which) {
  return which == "active" ? dds::topics::kActiveTrajectory : dds::topics::kReferenceTrajectory;
}

bool rigidBody(const service_kit::WorldStackConfig& config) {
  return config.dynamics == sim::DynamicsKind::kRigidBody;
}

dds::CollisionKind toDds(metrics::CollisionKind kind) {
  switch (kind) {
    case metrics::CollisionKind::kStaticObstacle:
      return dds::CollisionKind::kStaticObstacle;
    case metrics::CollisionKind::kDynamicObstacle:
      return dds::CollisionKind::kDynamicObstacle;
    case metrics::CollisionKind::kTeammate:
      return dds::CollisionKind::kTeammate;
  }
  return dds::CollisionKind::kStaticObstacle;
}

}  // namespace

WorldService::WorldService(service_kit::ServiceContext& context, const WorldOptions& options)
    : context_(context),
      options_(options),
      scenario_(context.config.scenario),
      config_(context.config.stack.world),
      run_(scenario::drawRun(scenario_, context.seed())),
      dynamics_(sim::makeDynamics(config_.dynamicsSetup(), scenario_, run_)),
      participant_(context.options.participant_profile, context.participantOptions()),
      lifecycle_(participant_, context.spec.name, std::nullopt),
      clock_writer_(participant_, dds::topics::kClock, dds::qos::kStateWriter, context.trace),
      odometry_writer_(participant_, dds::topics::kOdometry, dds::qos::kStateWriter, context.trace),
      teammate_writer_(participant_, dds::topics::kTeammateShapesStates, dds::qos::kStateWriter,
                       context.trace),
      collision_writer_(participant_, dds::topics::kCollisions, dds::qos::kEventWriter),
      goal_writer_(participant_, dds::topics::kGoals, dds::qos::kEventWriter),
      metrics_(bodies(run_), run_.obstacles.get(), scenario_.metrics),
      last_collisions_(run_.robots.size()),
      last_at_goal_(run_.robots.size(), false),
      goals_reached_(run_.robots.size(), 0),
      last_command_stamp_(run_.robots.size(), -1.0),
      measured_rtf_(config_.real_time_factor) {
  if (options_.expect_readers < 0) {
    throw service_kit::UsageError("--expect-readers must be >= 0");
  }
  std::string input_topic;
  if (rigidBody(config_)) {
    motor_reader_.emplace(participant_, dds::topics::kMotorSpeeds, dds::qos::kCommandReader, context.validation());
    input_topic = motor_reader_->topic();
  } else {
    trajectory_reader_.emplace(participant_, trajectoryTopic(config_.trajectory_topic), dds::qos::kTrajectoryReader,
                               context.validation());
    input_topic = trajectory_reader_->topic();
  }
  if (!dynamics_->obstacles().empty()) {
    obstacle_writer_.emplace(participant_, dds::topics::kDynamicObstacles, dds::qos::kStateWriter);
  }
  spdlog::info("entities created: participant '{}' on domain {}{}, writers {} {} {} {} {} {}{}, reader {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               dds::topics::kClock, dds::topics::kOdometry, dds::topics::kTeammateShapesStates,
               dds::topics::kCollisions, dds::topics::kGoals, dds::topics::kLifecycle,
               obstacle_writer_ ? std::string(" ") + dds::topics::kDynamicObstacles : std::string(), input_topic);
  spdlog::info("world drawn: seed {}, {} robots, {} obstacle boxes, {} dynamic obstacles, {} dynamics, step {} s, "
               "real-time factor {}{}",
               run_.seed, run_.robots.size(), run_.obstacles->boxes().size(), dynamics_->obstacles().size(),
               sim::toString(dynamics_->kind()), config_.step_s, config_.real_time_factor,
               config_.lock_step ? ", lock-step" : "");
  if (!options_.resume.is_null()) {
    restore(options_.resume);
  }
  lifecycle_.report(dds::LifecycleState::kConfigured,
                    std::string(sim::toString(dynamics_->kind())) + " world, " + std::to_string(run_.robots.size()) +
                        " robots, seed " + std::to_string(run_.seed) +
                        (options_.resume.is_null() ? std::string()
                                                   : fmt::format(", resumed at t = {:.3f} s", dynamics_->time())));
}

nlohmann::json WorldService::checkpointContent(std::int64_t step, double t) const {
  nlohmann::json collisions = nlohmann::json::array();
  for (const metrics::CollisionState& c : last_collisions_) {
    collisions.push_back({c.static_obstacle, c.dynamic_obstacle, c.teammate});
  }
  return nlohmann::json{{"scenario", scenario_.name},
                        {"seed", run_.seed},
                        {"robots", run_.robots.size()},
                        {"step", step},
                        {"time_s", t},
                        {"dynamics", dynamics_->saveState()},
                        {"world", {{"plans_received", plans_received_},
                                   {"commands_rejected", commands_rejected_},
                                   {"collision_events", collision_events_},
                                   {"goal_events", goal_events_},
                                   {"in_collision", collisions},
                                   {"at_goal", last_at_goal_},
                                   {"goals_reached", goals_reached_},
                                   {"motor_commands_received", commands_received_},
                                   {"lock_step_misses", lock_step_misses_},
                                   {"last_command_stamp_s", last_command_stamp_}}}};
}

void WorldService::restore(const nlohmann::json& checkpoint) {
  auto bad = [this](const std::string& what) {
    return service_kit::UsageError("--resume " + options_.resume_file + ": " + what);
  };
  try {
    if (checkpoint.value("scenario", std::string()) != scenario_.name ||
        checkpoint.value("seed", std::uint64_t{0}) != run_.seed ||
        checkpoint.value("robots", std::size_t{0}) != run_.robots.size()) {
      throw bad(fmt::format("the checkpoint is of scenario '{}' seed {} with {} robots, this world runs '{}' seed {} "
                            "with {} robots",
                            checkpoint.value("scenario", std::string("?")), checkpoint.value("seed", std::uint64_t{0}),
                            checkpoint.value("robots", std::size_t{0}), scenario_.name, run_.seed,
                            run_.robots.size()));
    }
    const auto step = checkpoint.at("step").get<std::int64_t>();
    const nlohmann::json& w = checkpoint.at("world");
    const auto at_goal = w.at("at_goal").get<std::vector<bool>>();
    const auto reached = w.at("goals_reached").get<std::vector<std::uint32_t>>();
    const nlohmann::json& collisions = w.at("in_collision");
    const auto stamps = w.at("last_command_stamp_s").get<std::vector<double>>();
    if (step < 0 || at_goal.size() != run_.robots.size() || reached.size() != run_.robots.size() ||
        collisions.size() != run_.robots.size() || stamps.size() != run_.robots.size()) {
      throw bad("the checkpoint's step or per-robot world state does not fit the scenario");
    }
    std::vector<metrics::CollisionState> in_collision(run_.robots.size());
    for (std::size_t i = 0; i < in_collision.size(); ++i) {
      in_collision[i] = {collisions.at(i).at(0).get<bool>(), collisions.at(i).at(1).get<bool>(),
                         collisions.at(i).at(2).get<bool>()};
    }
    dynamics_->restoreState(checkpoint.at("dynamics"));
    if (std::abs(dynamics_->time() - double(step) * config_.step_s) > 1e-6) {
      throw bad(fmt::format("the checkpoint's step {} is not at its time {} s with step_s {}", step,
                            dynamics_->time(), config_.step_s));
    }
    resume_step_ = step;
    plans_received_ = w.at("plans_received").get<std::uint64_t>();
    commands_rejected_ = w.at("commands_rejected").get<std::uint64_t>();
    collision_events_ = w.at("collision_events").get<std::uint64_t>();
    goal_events_ = w.at("goal_events").get<std::uint64_t>();
    commands_received_ = w.at("motor_commands_received").get<std::uint64_t>();
    lock_step_misses_ = w.at("lock_step_misses").get<std::uint64_t>();
    last_command_stamp_ = stamps;
    last_collisions_ = std::move(in_collision);
    last_at_goal_ = at_goal;
    goals_reached_ = reached;
    last_checkpoint_s_ = dynamics_->time();
  } catch (const sim::CheckpointError& e) {
    throw bad(e.what());
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("malformed world state: ") + e.what());
  }
  spdlog::info("resumed from the checkpoint at t = {:.3f} s (step {}): {} robots, {} dynamic obstacles",
               dynamics_->time(), resume_step_, run_.robots.size(), dynamics_->obstacles().size());
}

void WorldService::writeCheckpoint(std::int64_t step, double t) {
  if (options_.checkpoint.empty() || t < last_checkpoint_s_ + config_.checkpoint_period_s - kTimeEpsilon) {
    return;
  }
  last_checkpoint_s_ = t;
  try {
    sim::writeCheckpointFile(options_.checkpoint, checkpointContent(step, t));
    ++checkpoints_written_;
  } catch (const std::exception& e) {
    if (checkpoint_failures_++ == 0) {
      spdlog::error("checkpoint not written: {} (a restart resumes from the last one written)", e.what());
    }
  }
}

WorldService::~WorldService() = default;

std::vector<service_kit::StartCheck> WorldService::startChecks() const {
  const auto robots = static_cast<std::int32_t>(run_.robots.size());
  std::vector<service_kit::StartCheck> checks;
  if (motor_reader_) {
    checks.push_back({motor_reader_->topic(), "writers (safe_controller)", robots,
                      motor_reader_->statistics().endpoint.matched});
  } else {
    checks.push_back({trajectory_reader_->topic(), "writers (medium_horizon_planner)", robots,
                      trajectory_reader_->statistics().endpoint.matched});
  }
  checks.push_back({dds::topics::kOdometry, "readers (at least one per robot)", robots,
                    odometry_writer_.writer().status().matched});
  checks.push_back(service_kit::teammateReaders(context_.config, run_.robots.size(), options_.expect_readers,
                                                teammate_writer_.writer().status().matched));
  checks.push_back({dds::topics::kGoals, "readers (recorder)", options_.expect_readers, goal_writer_.status().matched});
  checks.push_back({dds::topics::kLifecycle, "readers (recorder)", options_.expect_readers,
                    lifecycle_.writer().status().matched});
  return checks;
}

bool WorldService::waitForPeers() {
  const auto robots = static_cast<std::int32_t>(run_.robots.size());
  const auto deadline = SteadyClock::now() + seconds(config_.start_timeout_s);
  const std::string unmatched = service_kit::missingEndpoints(startChecks());
  spdlog::info("waiting up to {} s for the endpoints of {} robot(s) and {} recorder(s): {}", config_.start_timeout_s,
               robots, options_.expect_readers, unmatched.empty() ? std::string("all matched") : unmatched);
  const double t0 = dynamics_->time();
  while (!context_.shutdown.requested()) {
    publishClock(t0);
    publishStates(t0);
    if (trajectory_reader_) {
      monitor_.observe(*trajectory_reader_);
    }
    if (motor_reader_) {
      monitor_.observe(*motor_reader_);
    }
    monitor_.observe(odometry_writer_.writer());
    monitor_.observe(teammate_writer_.writer());
    monitor_.observe(goal_writer_);
    const std::string missing = service_kit::missingEndpoints(startChecks());
    if (missing.empty()) {
      // Matching is seen per side: keep publishing the t = 0 state for a while, so that the
      // readers whose own side of the match completes a little later still receive it.
      const auto settled = SteadyClock::now() + std::chrono::milliseconds(300);
      while (SteadyClock::now() < settled && !context_.shutdown.requested()) {
        context_.shutdown.waitFor(std::chrono::milliseconds(50));
        publishClock(t0);
        publishStates(t0);
      }
      return true;
    }
    if (SteadyClock::now() > deadline) {
      spdlog::error("start timeout: after {} s still unmatched: {} (matching is counted per topic and does not name "
                    "the robot; see which robot processes are missing or still starting)",
                    config_.start_timeout_s, missing);
      return false;
    }
    context_.shutdown.waitFor(std::chrono::milliseconds(50));
  }
  return false;
}

void WorldService::receiveCommands(double t) {
  if (trajectory_reader_) {
    for (dds::TrajectorySample& s : trajectory_reader_->take()) {
      ++plans_received_;
      const std::uint32_t robot = s.header.robot_id.value;
      planning::TimedTrajectory timed{s.activation_time_s, s.plan_id, std::move(s.trajectory), 0.0};
      timed.speed_bound = timed.trajectory.maxDerivativeNormBound(1);
      const sim::CommandOutcome outcome = dynamics_->command(robot, std::move(timed));
      if (outcome == sim::CommandOutcome::kLate && late_log_.allow()) {
        spdlog::warn("robot {} plan {} arrived at t = {:.3f} s after its activation {:.3f} s: discarded "
                     "(App. C.5.2; {} more late plans not logged)",
                     robot, s.plan_id, t, s.activation_time_s, late_log_.heldBack());
      } else if (outcome != sim::CommandOutcome::kAccepted && outcome != sim::CommandOutcome::kLate) {
        ++commands_rejected_;
        if (rejected_log_.allow()) {
          spdlog::warn("robot {} plan {} rejected by the dynamics: {}", robot, s.plan_id, sim::toString(outcome));
        }
      }
    }
  }
  if (motor_reader_) {
    for (const dds::MotorSpeedsSample& s : motor_reader_->take()) {
      ++commands_received_;
      const std::uint32_t robot = s.header.robot_id.value;
      const sim::CommandOutcome outcome = dynamics_->command(robot, sim::MotorSpeedsCommand{s.speeds_radps});
      if (outcome == sim::CommandOutcome::kAccepted) {
        last_command_stamp_[robot] = std::max(last_command_stamp_[robot], s.header.stamp_s);
      } else {
        ++commands_rejected_;
        if (rejected_log_.allow()) {
          spdlog::warn("robot {} motor command at t = {:.3f} s rejected by the dynamics: {}", robot, t,
                       sim::toString(outcome));
        }
      }
    }
  }
  reportNotices();
}

void WorldService::waitForLockStep(double t) {
  auto waiting = [&] {
    for (std::size_t i = 0; i < last_command_stamp_.size(); ++i) {
      if (!dynamics_->commandsTimedOut(i) && last_command_stamp_[i] < t - kTimeEpsilon) {
        return true;
      }
    }
    return false;
  };
  const auto deadline = SteadyClock::now() + seconds(config_.lock_step_timeout_s);
  while (waiting() && !context_.shutdown.requested()) {
    const auto now = SteadyClock::now();
    if (now >= deadline) {
      ++lock_step_misses_;
      return;
    }
    motor_reader_->waitForData(std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(20)));
    receiveCommands(t);
  }
}

void WorldService::reportNotices() {
  for (const sim::DynamicsNotice& n : dynamics_->takeNotices()) {
    const RobotId id = run_.robots.at(n.robot).task.id;
    if (n.kind == sim::DynamicsNotice::Kind::kCommandTimeout) {
      spdlog::warn("robot {}: no motor command for {} s at t = {:.3f} s: ramping down to the safe descent", id.value,
                   config_.rigid_body.command_timeout_s, n.time);
    } else {
      spdlog::info("robot {}: motor commands resumed at t = {:.3f} s", id.value, n.time);
    }
  }
}

void WorldService::advance(double t_prev, double t) {
  // The lab's sampling rule (lab/simulation.hpp): no robot or obstacle moves more than
  // collision_sample_distance between two collision samples.
  const double v_max = dynamics_->speedBound(t);
  const double wanted = std::ceil(v_max * (t - t_prev) / scenario_.simulation.collision_sample_distance);
  const auto substeps = static_cast<int>(std::clamp(std::isfinite(wanted) ? wanted : 1e9, 1.0,
                                                    double(scenario_.simulation.max_samples_per_period)));
  for (int j = 1; j <= substeps; ++j) {
    const double tj = j == substeps ? t : t_prev + (t - t_prev) * double(j) / double(substeps);
    dynamics_->advanceTo(tj);
    if (dynamics_->time() > metrics_.time() + kTimeEpsilon) {
      recordMetrics(dynamics_->time());
    }
  }
  reportNotices();
}

void WorldService::recordMetrics(double t) {
  Points positions(run_.robots.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    positions[i] = dynamics_->robot(i).position;
  }
  std::vector<geometry::AlignedBox> obstacles;
  for (const sim::ObstacleState& o : dynamics_->obstacles()) {
    obstacles.push_back(o.occupied());
  }
  metrics_.record(t, positions, obstacles);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const metrics::CollisionState& now = metrics_.collisions(i);
    const metrics::CollisionState& before = last_collisions_[i];
    const std::pair<bool, bool> flags[] = {{before.static_obstacle, now.static_obstacle},
                                           {before.dynamic_obstacle, now.dynamic_obstacle},
                                           {before.teammate, now.teammate}};
    for (int k = 0; k < 3; ++k) {
      const auto kind = static_cast<metrics::CollisionKind>(k);
      const auto [was, is] = flags[k];
      if (was == is) {
        continue;
      }
      // One event where a contact begins and one where it ends (the first sample out of
      // contact), so that tools/report measures the contact's duration.
      dds::CollisionEventSample e;
      e.header.stamp_s = t;
      e.header.robot_id = run_.robots[i].task.id;
      e.kind = toDds(kind);
      e.position = positions[i];
      e.ended = was;
      if (is) {
        ++collision_events_;
      }
      spdlog::info("collision {}: robot {} with {} at t = {:.3f} s", is ? "began" : "ended", e.header.robot_id.value,
                   dds::toString(e.kind), t);
      collision_writer_.write(std::move(e));
    }
    last_collisions_[i] = now;
    const bool at_goal = metrics_.atGoal(i);
    if (at_goal && !last_at_goal_[i]) {
      dds::GoalReachedEventSample g;
      g.header.stamp_s = t;
      g.header.robot_id = run_.robots[i].task.id;
      g.goal = run_.robots[i].goal;
      g.goal_index = goals_reached_[i]++;
      ++goal_events_;
      spdlog::info("goal: robot {} reached its goal at t = {:.3f} s", g.header.robot_id.value, t);
      goal_writer_.write(std::move(g));
    }
    last_at_goal_[i] = at_goal;
  }
}

void WorldService::publishClock(double t) {
  dds::ClockSample c;
  c.header.stamp_s = t;
  c.wall_time_s = service_kit::wallNow();
  c.real_time_factor = measured_rtf_;
  clock_writer_.write(std::move(c));
}

void WorldService::publishStates(double t) {
  for (std::size_t i = 0; i < run_.robots.size(); ++i) {
    const RobotId id = run_.robots[i].task.id;
    const sim::RobotState state = dynamics_->robot(i);
    dds::OdometrySample odometry;
    odometry.header.stamp_s = t;
    odometry.header.robot_id = id;
    odometry.position = state.position;
    odometry.velocity = state.velocity;
    odometry.acceleration = state.acceleration;
    odometry.orientation = state.orientation;
    odometry.angular_velocity = state.angular_velocity;
    dds::TeammateShapeStateSample teammate;
    teammate.header = odometry.header;
    teammate.shape = run_.robots[i].task.shape;
    teammate.position = odometry.position;
    teammate.velocity = odometry.velocity;
    odometry_writer_.write(std::move(odometry));
    teammate_writer_.write(std::move(teammate));
  }
  if (obstacle_writer_) {
    dds::DynamicObstaclesSample sample;
    sample.header.stamp_s = t;
    for (const sim::ObstacleState& o : dynamics_->obstacles()) {
      sample.obstacles.push_back(dds::ObstacleShapeState{o.id, o.shape, o.position, o.velocity});
    }
    obstacle_writer_->write(std::move(sample));
  }
}

std::optional<std::string> WorldService::endReason(double t) const {
  if (metrics_.allAtGoal()) {
    return std::string("all_at_goal");
  }
  if (scenario_.metrics.stop_when_settled && metrics_.settled()) {
    return std::string("settled");
  }
  if (t >= scenario_.duration - kTimeEpsilon) {
    return std::string("duration");
  }
  if (context_.shutdown.requested()) {
    return std::string("signal");
  }
  return std::nullopt;
}

void WorldService::linger(double t) {
  const auto until = SteadyClock::now() + seconds(config_.end_linger_s);
  // The final states are republished too: on a lossy link a single best-effort sample may be the
  // one that is dropped.
  while (SteadyClock::now() < until) {
    publishClock(t);
    publishStates(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string WorldService::summaryDetail(const std::string& end_reason, double t) const {
  const sim::DynamicsCounters& c = dynamics_->counters();
  nlohmann::json collisions{{"static_obstacle", 0}, {"dynamic_obstacle", 0}, {"teammate", 0}};
  for (const metrics::CollisionEpisode& e : metrics_.episodes()) {
    collisions[metrics::toString(e.kind)] = collisions[metrics::toString(e.kind)].get<int>() + 1;
  }
  nlohmann::json j{{"end_reason", end_reason},
                   {"end_time_s", t},
                   {"dynamics", sim::toString(dynamics_->kind())},
                   {"collision_events", collision_events_},
                   {"collision_episodes", collisions},
                   {"goal_events", goal_events_},
                   {"rejected_samples", monitor_.rejectedTotal()},
                   {"rejected_commands", commands_rejected_}};
  if (!options_.checkpoint.empty()) {
    j["checkpoints_written"] = checkpoints_written_;
    j["checkpoint_failures"] = checkpoint_failures_;
  }
  if (resume_step_ > 0) {
    j["resumed_at_s"] = double(resume_step_) * config_.step_s;
  }
  if (trajectory_reader_) {
    j["plans_received"] = plans_received_;
    j["plans_late"] = c.late;
    j["plans_activated"] = c.activated;
  } else {
    j["motor_commands_received"] = commands_received_;
    j["command_timeouts"] = c.command_timeouts;
    j["command_resumes"] = c.command_resumes;
    j["lock_step_misses"] = lock_step_misses_;
  }
  return j.dump();
}

int WorldService::run() {
  if (!waitForPeers()) {
    const bool signalled = context_.shutdown.requested();
    lifecycle_.report(signalled ? dds::LifecycleState::kStopped : dds::LifecycleState::kFailed,
                      signalled ? summaryDetail("signal", 0.0) : "robot processes did not match before start_timeout_s");
    return signalled ? service_kit::kExitOk : service_kit::kExitFailure;
  }
  std::int64_t k = resume_step_;
  double t = dynamics_->time();
  lifecycle_.report(dds::LifecycleState::kRunning,
                    k == 0 ? std::string("clock started") : fmt::format("clock resumed at t = {:.3f} s", t));
  recordMetrics(t);
  const double dt = config_.step_s;
  const auto odometry_every = std::max<std::int64_t>(1, std::llround(config_.odometry_period_s / dt));
  // Wall time runs from where it would have been at t (the real-time factor's schedule resumes).
  const auto wall_start = SteadyClock::now() - (config_.real_time_factor > 0.0
                                                    ? seconds(t / config_.real_time_factor)
                                                    : std::chrono::nanoseconds(0));
  std::deque<std::pair<SteadyClock::time_point, double>> rate_window;
  writeCheckpoint(k, t);
  std::optional<std::string> reason;
  while (!(reason = endReason(t))) {
    ++k;
    const double t_prev = t;
    t = double(k) * dt;
    if (config_.real_time_factor > 0.0) {
      const auto target = wall_start + seconds(t / config_.real_time_factor);
      const auto now = SteadyClock::now();
      if (target > now) {
        context_.shutdown.waitFor(target - now);
      }
    }
    advance(t_prev, t);
    receiveCommands(t);
    rate_window.emplace_back(SteadyClock::now(), t);
    while (rate_window.size() > 2 && rate_window.back().first - rate_window.front().first > std::chrono::seconds(1)) {
      rate_window.pop_front();
    }
    const double wall_span =
        std::chrono::duration<double>(rate_window.back().first - rate_window.front().first).count();
    if (wall_span > 0.0) {
      measured_rtf_ = (rate_window.back().second - rate_window.front().second) / wall_span;
    }
    publishClock(t);
    if (k % odometry_every == 0) {
      publishStates(t);
      writeCheckpoint(k, t);
      if (config_.lock_step) {
        waitForLockStep(t);
      }
    }
    if (trajectory_reader_) {
      monitor_.observe(*trajectory_reader_);
    }
    if (motor_reader_) {
      monitor_.observe(*motor_reader_);
    }
    monitor_.observe(odometry_writer_.writer());
    monitor_.observe(collision_writer_);
  }
  publishStates(t);
  const sim::DynamicsCounters& c = dynamics_->counters();
  spdlog::info("run ended: {} at t = {:.3f} s ({} plans received, {} late, {} activated, {} motor commands, {} "
               "command timeouts, {} collision events, {} goal events)",
               *reason, t, plans_received_, c.late, c.activated, commands_received_, c.command_timeouts,
               collision_events_, goal_events_);
  for (const metrics::CollisionEpisode& e : metrics_.episodes()) {
    spdlog::info("collision episode: robot {} with {} from t = {:.3f} s to {}", run_.robots[e.robot].task.id.value,
                 metrics::toString(e.kind), e.start_s, e.ongoing() ? std::string("the end") : fmt::format("{:.3f} s", e.end_s));
  }
  lifecycle_.report(dds::LifecycleState::kStopping, summaryDetail(*reason, t));
  linger(t);
  lifecycle_.report(dds::LifecycleState::kStopped, summaryDetail(*reason, t));
  linger(t);
  return service_kit::kExitOk;
}

}  // namespace mrnav::world
