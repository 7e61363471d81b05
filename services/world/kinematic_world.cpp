#include "world/kinematic_world.hpp"

#include "dds/topics.hpp"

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

std::vector<metrics::RobotBody> bodies(const scenario::RunSetup& world) {
  std::vector<metrics::RobotBody> out;
  for (const scenario::RobotSetup& r : world.robots) {
    out.push_back(metrics::RobotBody{r.task.shape, r.goal});
  }
  return out;
}

const char* trajectoryTopic(const std::string& which) {
  return which == "active" ? dds::topics::kActiveTrajectory : dds::topics::kReferenceTrajectory;
}

}  // namespace

void RobotMotion::enqueue(TimedTrajectory trajectory) {
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const TimedTrajectory& p) {
                                  return p.activation_s >= trajectory.activation_s - kTimeEpsilon;
                                }),
                 pending_.end());
  pending_.push_back(std::move(trajectory));
  std::sort(pending_.begin(), pending_.end(), [](const TimedTrajectory& a, const TimedTrajectory& b) {
    return a.activation_s < b.activation_s;
  });
}

bool RobotMotion::activate(double t) {
  auto due = pending_.end();
  for (auto it = pending_.begin(); it != pending_.end() && it->activation_s <= t + kTimeEpsilon; ++it) {
    due = it;
  }
  if (due == pending_.end()) {
    return false;
  }
  active_ = std::move(*due);
  pending_.erase(pending_.begin(), std::next(due));
  return true;
}

Vector3 RobotMotion::derivative(double t, int k) const {
  if (!active_) {
    return k == 0 ? hold_ : Vector3::Zero();
  }
  return planning::playback(*active_, t, k);
}

KinematicWorld::KinematicWorld(service_kit::ServiceContext& context, const WorldOptions& options)
    : context_(context),
      options_(options),
      scenario_(context.config.scenario),
      config_(context.config.stack.world),
      world_(scenario::drawRun(scenario_, context.seed())),
      participant_(context.options.participant_profile, context.participantOptions()),
      lifecycle_(participant_, context.spec.name, std::nullopt),
      clock_writer_(participant_, dds::topics::kClock, dds::qos::kStateWriter, context.trace),
      odometry_writer_(participant_, dds::topics::kOdometry, dds::qos::kStateWriter, context.trace),
      teammate_writer_(participant_, dds::topics::kTeammateShapesStates, dds::qos::kStateWriter,
                       context.trace),
      collision_writer_(participant_, dds::topics::kCollisions, dds::qos::kEventWriter),
      goal_writer_(participant_, dds::topics::kGoals, dds::qos::kEventWriter),
      trajectory_reader_(participant_, trajectoryTopic(config_.trajectory_topic), dds::qos::kTrajectoryReader,
                         context.validation()),
      metrics_(bodies(world_), world_.obstacles.get(), scenario_.metrics),
      last_collisions_(world_.robots.size()),
      last_at_goal_(world_.robots.size(), false),
      goals_reached_(world_.robots.size(), 0),
      measured_rtf_(config_.real_time_factor) {
  if (options_.expect_readers < 0) {
    throw service_kit::UsageError("--expect-readers must be >= 0");
  }
  for (const scenario::RobotSetup& r : world_.robots) {
    motions_.emplace_back(r.start);
  }
  spdlog::info("entities created: participant '{}' on domain {}{}, writers {} {} {} {} {} {}, reader {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               dds::topics::kClock, dds::topics::kOdometry, dds::topics::kTeammateShapesStates,
               dds::topics::kCollisions, dds::topics::kGoals, dds::topics::kLifecycle,
               trajectory_reader_.topic());
  spdlog::info("world drawn: seed {}, {} robots, {} obstacle boxes, step {} s, real-time factor {}",
               world_.seed, world_.robots.size(), world_.obstacles->boxes().size(), config_.step_s,
               config_.real_time_factor);
  lifecycle_.report(dds::LifecycleState::kConfigured, "kinematic world, " + std::to_string(world_.robots.size()) +
                                                          " robots, seed " + std::to_string(world_.seed));
}

KinematicWorld::~KinematicWorld() = default;

bool KinematicWorld::waitForPeers() {
  const auto robots = static_cast<std::int32_t>(world_.robots.size());
  const auto deadline = SteadyClock::now() + seconds(config_.start_timeout_s);
  spdlog::info("waiting up to {} s for {} planner(s) and {} recorder(s)", config_.start_timeout_s, robots,
               options_.expect_readers);
  while (!context_.shutdown.requested()) {
    publishClock(0.0);
    publishStates(0.0);
    monitor_.observe(trajectory_reader_);
    monitor_.observe(odometry_writer_.writer());
    monitor_.observe(goal_writer_);
    const bool planners = trajectory_reader_.statistics().endpoint.matched >= robots &&
                          odometry_writer_.writer().status().matched >= robots;
    const bool recorders = goal_writer_.status().matched >= options_.expect_readers &&
                           lifecycle_.writer().status().matched >= options_.expect_readers;
    if (planners && recorders) {
      // Let the last matched peers receive the t = 0 state before time starts.
      context_.shutdown.waitFor(std::chrono::milliseconds(300));
      publishClock(0.0);
      publishStates(0.0);
      return true;
    }
    if (SteadyClock::now() > deadline) {
      spdlog::error("start timeout: {} of {} planners matched, {} of {} recorders",
                    trajectory_reader_.statistics().endpoint.matched, robots, goal_writer_.status().matched,
                    options_.expect_readers);
      return false;
    }
    context_.shutdown.waitFor(std::chrono::milliseconds(50));
  }
  return false;
}

void KinematicWorld::receiveTrajectories(double t) {
  for (dds::TrajectorySample& s : trajectory_reader_.take()) {
    ++plans_received_;
    const std::uint32_t robot = s.header.robot_id.value;
    if (s.activation_time_s < t - kTimeEpsilon) {
      ++plans_late_;
      if (late_log_.allow()) {
        spdlog::warn("robot {} plan {} arrived at t = {:.3f} s after its activation {:.3f} s: discarded "
                     "(App. C.5.2; {} more late plans not logged)",
                     robot, s.plan_id, t, s.activation_time_s, late_log_.heldBack());
      }
      continue;
    }
    TimedTrajectory timed{s.activation_time_s, s.plan_id, std::move(s.trajectory), 0.0};
    timed.speed_bound = timed.trajectory.maxDerivativeNormBound(1);
    motions_.at(robot).enqueue(std::move(timed));
  }
  for (RobotMotion& m : motions_) {
    if (m.activate(t)) {
      ++plans_activated_;
    }
  }
}

void KinematicWorld::publishClock(double t) {
  dds::ClockSample c;
  c.header.stamp_s = t;
  c.wall_time_s = service_kit::wallNow();
  c.real_time_factor = measured_rtf_;
  clock_writer_.write(std::move(c));
}

void KinematicWorld::publishStates(double t) {
  for (std::size_t i = 0; i < motions_.size(); ++i) {
    const RobotId id = world_.robots[i].task.id;
    dds::OdometrySample odometry;
    odometry.header.stamp_s = t;
    odometry.header.robot_id = id;
    odometry.position = motions_[i].derivative(t, 0);
    odometry.velocity = motions_[i].derivative(t, 1);
    odometry.acceleration = motions_[i].derivative(t, 2);
    dds::TeammateShapeStateSample teammate;
    teammate.header = odometry.header;
    teammate.shape = world_.robots[i].task.shape;
    teammate.position = odometry.position;
    teammate.velocity = odometry.velocity;
    odometry_writer_.write(std::move(odometry));
    teammate_writer_.write(std::move(teammate));
  }
}

void KinematicWorld::recordMetrics(double t_prev, double t) {
  double v_max = 0.0;
  for (const RobotMotion& m : motions_) {
    v_max = std::max(v_max, m.speedBound());
  }
  // The lab's sampling rule (lab/simulation.hpp): no robot moves more than
  // collision_sample_distance between two collision samples.
  const double wanted = std::ceil(v_max * (t - t_prev) / scenario_.simulation.collision_sample_distance);
  const auto substeps = static_cast<int>(std::clamp(std::isfinite(wanted) ? wanted : 1e9, 1.0,
                                                    double(scenario_.simulation.max_samples_per_period)));
  Points positions(motions_.size());
  for (int j = 1; j <= substeps; ++j) {
    const double tj = j == substeps ? t : t_prev + (t - t_prev) * double(j) / double(substeps);
    for (std::size_t i = 0; i < motions_.size(); ++i) {
      positions[i] = motions_[i].derivative(tj, 0);
    }
    metrics_.record(tj, positions);
    for (std::size_t i = 0; i < motions_.size(); ++i) {
      const metrics::CollisionState& now = metrics_.collisions(i);
      const std::pair<bool, dds::CollisionKind> kinds[] = {
          {now.static_obstacle && !last_collisions_[i].static_obstacle, dds::CollisionKind::kStaticObstacle},
          {now.dynamic_obstacle && !last_collisions_[i].dynamic_obstacle, dds::CollisionKind::kDynamicObstacle},
          {now.teammate && !last_collisions_[i].teammate, dds::CollisionKind::kTeammate}};
      for (const auto& [started, kind] : kinds) {
        if (!started) {
          continue;
        }
        dds::CollisionEventSample e;
        e.header.stamp_s = tj;
        e.header.robot_id = world_.robots[i].task.id;
        e.kind = kind;
        e.position = positions[i];
        ++collision_events_;
        spdlog::info("collision: robot {} with {} at t = {:.3f} s", e.header.robot_id.value, dds::toString(kind), tj);
        collision_writer_.write(std::move(e));
      }
      last_collisions_[i] = now;
      const bool at_goal = metrics_.atGoal(i);
      if (at_goal && !last_at_goal_[i]) {
        dds::GoalReachedEventSample g;
        g.header.stamp_s = tj;
        g.header.robot_id = world_.robots[i].task.id;
        g.goal = world_.robots[i].goal;
        g.goal_index = goals_reached_[i]++;
        ++goal_events_;
        spdlog::info("goal: robot {} reached its goal at t = {:.3f} s", g.header.robot_id.value, tj);
        goal_writer_.write(std::move(g));
      }
      last_at_goal_[i] = at_goal;
    }
  }
}

std::optional<std::string> KinematicWorld::endReason(double t) const {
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

void KinematicWorld::linger(double t) {
  const auto until = SteadyClock::now() + seconds(config_.end_linger_s);
  // The final states are republished too: on a lossy link a single best-effort sample may be the
  // one that is dropped.
  while (SteadyClock::now() < until) {
    publishClock(t);
    publishStates(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string KinematicWorld::summaryDetail(const std::string& end_reason, double t) const {
  nlohmann::json j{{"end_reason", end_reason},
                   {"end_time_s", t},
                   {"plans_received", plans_received_},
                   {"plans_late", plans_late_},
                   {"plans_activated", plans_activated_},
                   {"collision_events", collision_events_},
                   {"goal_events", goal_events_},
                   {"rejected_samples", monitor_.rejectedTotal()}};
  return j.dump();
}

int KinematicWorld::run() {
  if (!waitForPeers()) {
    const bool signalled = context_.shutdown.requested();
    lifecycle_.report(signalled ? dds::LifecycleState::kStopped : dds::LifecycleState::kFailed,
                      signalled ? summaryDetail("signal", 0.0) : "planners did not match before start_timeout_s");
    return signalled ? service_kit::kExitOk : service_kit::kExitFailure;
  }
  lifecycle_.report(dds::LifecycleState::kRunning, "clock started");
  metrics_.record(0.0, [&] {
    Points p;
    for (const RobotMotion& m : motions_) {
      p.push_back(m.derivative(0.0, 0));
    }
    return p;
  }());
  const double dt = config_.step_s;
  const auto odometry_every = std::max<std::int64_t>(1, std::llround(config_.odometry_period_s / dt));
  const auto wall_start = SteadyClock::now();
  std::deque<std::pair<SteadyClock::time_point, double>> rate_window;
  std::int64_t k = 0;
  double t = 0.0;
  std::optional<std::string> reason;
  while (!(reason = endReason(t))) {
    ++k;
    const double t_prev = t;
    t = double(k) * dt;
    const auto target = wall_start + seconds(t / config_.real_time_factor);
    const auto now = SteadyClock::now();
    if (target > now) {
      context_.shutdown.waitFor(target - now);
    }
    receiveTrajectories(t);
    recordMetrics(t_prev, t);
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
    }
    monitor_.observe(trajectory_reader_);
    monitor_.observe(odometry_writer_.writer());
    monitor_.observe(collision_writer_);
  }
  publishStates(t);
  spdlog::info("run ended: {} at t = {:.3f} s ({} plans received, {} late, {} activated, {} collision events, "
               "{} goal events)",
               *reason, t, plans_received_, plans_late_, plans_activated_, collision_events_, goal_events_);
  lifecycle_.report(dds::LifecycleState::kStopping, summaryDetail(*reason, t));
  linger(t);
  lifecycle_.report(dds::LifecycleState::kStopped, summaryDetail(*reason, t));
  linger(t);
  return service_kit::kExitOk;
}

}  // namespace mrnav::world
