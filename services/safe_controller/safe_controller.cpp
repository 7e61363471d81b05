#include "safe_controller/safe_controller.hpp"

#include "core/config.hpp"
#include "dds/topics.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

namespace mrnav::safe_controller {
namespace {

constexpr double kTimeEpsilon = 1e-9;
constexpr auto kWaitSlice = std::chrono::milliseconds(100);

const char* trajectoryTopic(const std::string& which) {
  return which == "active" ? dds::topics::kActiveTrajectory : dds::topics::kReferenceTrajectory;
}

double boundingRadius(const geometry::AlignedBox& box) { return 0.5 * box.size().norm(); }

/// The vehicle this robot flies: the rigid-body world's parameters of it.
const control::QuadrotorParams& vehicleOf(const service_kit::ServiceContext& context, RobotId robot) {
  return context.config.stack.world.rigid_body.vehicleOf(robot.value);
}

}  // namespace

SafeController::SafeController(service_kit::ServiceContext& context)
    : context_(context),
      scenario_(context.config.scenario),
      config_(context.config.stack.controller),
      robot_(context.robot()),
      world_(scenario::drawRun(scenario_, context.seed())),
      setup_(world_.robots.at(robot_.value)),
      lee_(vehicleOf(context, robot_), config_.lee),
      sbc_(config_.safety),
      shape_(setup_.task.shape),
      radius_(boundingRadius(setup_.task.shape)),
      participant_(context.options.participant_profile, context.participantOptions()),
      lifecycle_(participant_, context.spec.name, robot_),
      clock_(context.makeClock(participant_)),
      odometry_reader_(participant_, dds::topics::kOdometry, dds::qos::kStateReader, context.validation()),
      teammate_reader_(participant_, dds::topics::kTeammateShapesStates, dds::qos::kStateReader,
                       context.validation()),
      obstacle_reader_(participant_, dds::topics::kDynamicObstacles, dds::qos::kStateReader, context.validation()),
      motor_writer_(participant_, dds::topics::kMotorSpeeds, dds::qos::kCommandWriter, context.trace),
      motion_(setup_.start) {
  if (config_.reference == "desired") {
    motion_.enqueue(planning::TimedTrajectory{0.0, 0, setup_.task.desired, 0.0});
    motion_.activate(0.0);
  } else {
    trajectory_reader_ = std::make_unique<dds::Reader<msgs::Trajectory>>(
        participant_, trajectoryTopic(config_.reference), dds::qos::kTrajectoryReader, context.validation());
  }
  for (const map::ObstacleBox& o : world_.obstacles->boxes()) {
    const std::vector<control::SbcNeighbour> spheres = control::coveringSpheres(o.box.min(), o.box.max());
    static_spheres_.insert(static_spheres_.end(), spheres.begin(), spheres.end());
  }
  spdlog::info("config loaded: controller {}", core::describeConfig(config_));
  spdlog::info("robot {}: bounding radius {:.3f} m, SBC {}, tracking {} trajectory, {} static obstacle spheres "
               "from the scenario map (in-process: no map_server yet), control rate <= {} Hz",
               robot_.value, radius_, config_.sbc ? "on" : "off", config_.reference, static_spheres_.size(),
               config_.lee.rate_hz);
  spdlog::info("entities created: participant '{}' on domain {}{}, readers {} {} {} {}, writers {} {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               dds::topics::kOdometry, dds::topics::kTeammateShapesStates, dds::topics::kDynamicObstacles,
               trajectory_reader_ ? trajectory_reader_->topic() : std::string("(desired: none)"),
               dds::topics::kMotorSpeeds, dds::topics::kLifecycle);
  lifecycle_.report(dds::LifecycleState::kConfigured, std::string("Lee controller, SBC ") +
                                                          (config_.sbc ? "on" : "off") + ", reference " +
                                                          config_.reference);
}

SafeController::~SafeController() = default;

void SafeController::receive() {
  for (dds::OdometrySample& o : odometry_reader_.take()) {
    if (o.header.robot_id == robot_) {
      pending_odometry_.push_back(std::move(o));
    }
  }
  service_kit::keepNewest(teammates_, teammate_reader_.take(), robot_);
  for (dds::DynamicObstaclesSample& s : obstacle_reader_.take()) {
    if (!obstacles_ || s.header.stamp_s >= obstacles_->header.stamp_s) {
      obstacles_ = std::move(s);
    }
  }
  if (trajectory_reader_) {
    const double now = clock_->now();
    for (dds::TrajectorySample& s : trajectory_reader_->take()) {
      if (s.header.robot_id != robot_) {
        continue;
      }
      ++stats_.trajectories;
      if (s.activation_time_s < now - kTimeEpsilon) {
        ++stats_.late_trajectories;
        if (late_log_.allow()) {
          spdlog::warn("plan {} arrived at t = {:.3f} s after its activation {:.3f} s: discarded (App. C.5.2; {} "
                       "more not logged)",
                       s.plan_id, now, s.activation_time_s, late_log_.heldBack());
        }
        continue;
      }
      motion_.enqueue(planning::TimedTrajectory{s.activation_time_s, s.plan_id, std::move(s.trajectory), 0.0});
    }
    monitor_.observe(*trajectory_reader_);
  }
  monitor_.observe(odometry_reader_);
  monitor_.observe(teammate_reader_);
  monitor_.observe(obstacle_reader_);
  monitor_.observe(motor_writer_.writer());
}

control::ReferenceSample SafeController::referenceAt(double t) const {
  // Before the first trajectory RobotMotion holds the start at rest.
  control::ReferenceSample ref;
  ref.position = motion_.derivative(t, 0);
  ref.velocity = motion_.derivative(t, 1);
  ref.acceleration = motion_.derivative(t, 2);
  return ref;
}

std::vector<control::SbcNeighbour> SafeController::neighbours(const Vector3& ego, double t) const {
  std::vector<control::SbcNeighbour> out;
  const double reach = config_.safety.sensing_range + config_.safety.margin + radius_;
  const auto near = [&](const Vector3& centre, double radius) { return (centre - ego).norm() - radius <= reach; };
  for (const auto& [id, s] : teammates_) {
    if (t - s.header.stamp_s > config_.neighbour_timeout_s) {
      continue;
    }
    const Vector3 centre = s.position + s.shape.center();
    const double radius = boundingRadius(s.shape);
    if (near(centre, radius)) {
      out.push_back({control::NeighbourKind::kTeammate, centre, s.velocity, radius, 0.0});
    }
  }
  if (obstacles_ && t - obstacles_->header.stamp_s <= config_.neighbour_timeout_s) {
    for (const dds::ObstacleShapeState& o : obstacles_->obstacles) {
      // Constant velocity since the sample (App. C.6).
      const Vector3 centre = o.position + o.shape.center() + o.velocity * std::max(0.0, t - obstacles_->header.stamp_s);
      const double radius = boundingRadius(o.shape);
      if (near(centre, radius)) {
        out.push_back({control::NeighbourKind::kDynamicObstacle, centre, o.velocity, radius, 0.0});
      }
    }
  }
  for (const control::SbcNeighbour& s : static_spheres_) {
    if (near(s.position, s.radius)) {
      out.push_back(s);
    }
  }
  return out;
}

void SafeController::step(const dds::OdometrySample& odometry) {
  const auto started = std::chrono::steady_clock::now();
  const double t = odometry.header.stamp_s;
  if (trajectory_reader_) {
    motion_.activate(t);
  }
  const control::ReferenceSample ref = referenceAt(t);
  control::VehicleState state;
  state.position = odometry.position;
  state.velocity = odometry.velocity;
  state.orientation = odometry.orientation;
  state.angular_velocity = odometry.angular_velocity;
  const double tracking_error = (state.position - ref.position).norm();
  stats_.max_tracking_error_m = std::max(stats_.max_tracking_error_m, tracking_error);
  stats_.sum_sq_tracking_error_m2 += tracking_error * tracking_error;
  Vector3 acceleration = lee_.desiredAcceleration(state, ref);
  if (config_.sbc) {
    const Vector3 centre = state.position + shape_.center();
    const control::SbcResult safe =
        sbc_.filter({centre, state.velocity, radius_}, acceleration, neighbours(centre, t));
    acceleration = safe.acceleration;
    switch (safe.status) {
      case control::SbcStatus::kUnmodified:
        ++stats_.unmodified;
        break;
      case control::SbcStatus::kModified:
        ++stats_.modified;
        break;
      case control::SbcStatus::kBraking:
        ++stats_.braking;
        if (braking_log_.allow()) {
          spdlog::warn("t = {:.3f} s: SBC infeasible{} with {} rows (min h {:.3f} m/s): braking; {} similar "
                       "warnings suppressed",
                       t, safe.solver_failed ? " (solver failure)" : "", safe.rows, safe.min_h,
                       braking_log_.heldBack());
        }
        break;
    }
    stats_.solver_failures += safe.solver_failed ? 1 : 0;
    stats_.inside_safety += safe.inside > 0 ? 1 : 0;
  }
  const control::ControlOutput out = lee_.command(state, acceleration, ref.yaw, ref.yaw_rate);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  stats_.max_step_us = std::max(stats_.max_step_us, us);
  stats_.sum_step_us += us;
  dds::MotorSpeedsSample cmd;
  cmd.header.stamp_s = t;
  cmd.header.time_source = clock_->source();
  cmd.header.robot_id = robot_;
  for (int i = 0; i < 4; ++i) {
    cmd.speeds_radps[static_cast<std::size_t>(i)] = out.rotor_speeds[i];
  }
  if (!motor_writer_.write(std::move(cmd))) {
    spdlog::warn("t = {:.3f} s: motor command refused by Fast DDS", t);
  }
  ++stats_.steps;
  last_command_stamp_ = t;
}

std::string SafeController::statisticsDetail() const {
  const nlohmann::json j{{"control_steps", stats_.steps},
                         {"sbc", config_.sbc},
                         {"sbc_unmodified", stats_.unmodified},
                         {"sbc_modified", stats_.modified},
                         {"sbc_braking", stats_.braking},
                         {"sbc_solver_failures", stats_.solver_failures},
                         {"steps_inside_safety_distance", stats_.inside_safety},
                         {"trajectories_received", stats_.trajectories},
                         {"late_trajectories", stats_.late_trajectories},
                         {"max_step_us", stats_.max_step_us},
                         {"mean_step_us", stats_.steps > 0 ? stats_.sum_step_us / double(stats_.steps) : 0.0},
                         {"max_tracking_error_m", stats_.max_tracking_error_m},
                         {"rms_tracking_error_m",
                          stats_.steps > 0 ? std::sqrt(stats_.sum_sq_tracking_error_m2 / double(stats_.steps)) : 0.0},
                         {"rejected_samples", monitor_.rejectedTotal()}};
  return j.dump();
}

int SafeController::run() {
  lifecycle_.report(dds::LifecycleState::kRunning, "controlling on every odometry sample");
  const double min_period = 1.0 / config_.lee.rate_hz;
  bool first = true;
  while (!context_.shutdown.requested()) {
    odometry_reader_.waitForData(kWaitSlice);
    receive();
    if (pending_odometry_.empty()) {
      continue;
    }
    // Only the newest own sample matters; older ones queued behind it are stale.
    const auto newest = std::max_element(
        pending_odometry_.begin(), pending_odometry_.end(),
        [](const dds::OdometrySample& a, const dds::OdometrySample& b) { return a.header.stamp_s < b.header.stamp_s; });
    const dds::OdometrySample odometry = *newest;
    pending_odometry_.clear();
    if (odometry.header.stamp_s < last_command_stamp_ + min_period - 1e-6 && odometry.header.stamp_s > 0.0) {
      continue;
    }
    if (first) {
      spdlog::info("first own odometry at t = {:.3f} s", odometry.header.stamp_s);
      first = false;
    }
    step(odometry);
  }
  lifecycle_.report(dds::LifecycleState::kStopping, "signal " + std::to_string(context_.shutdown.signalNumber()));
  spdlog::info("control: {} steps, SBC {} unmodified / {} modified / {} braking, {} late trajectories", stats_.steps,
               stats_.unmodified, stats_.modified, stats_.braking, stats_.late_trajectories);
  lifecycle_.report(dds::LifecycleState::kStopped, statisticsDetail());
  std::this_thread::sleep_for(participant_.impaired() ? std::chrono::seconds(3) : std::chrono::seconds(1));
  return service_kit::kExitOk;
}

}  // namespace mrnav::safe_controller
