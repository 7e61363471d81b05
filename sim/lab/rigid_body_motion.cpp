#include "lab/rigid_body_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/config.hpp"
#include "dynamics/box_merge.hpp"
#include "dynamics/make_dynamics.hpp"
#include "lab/run_support.hpp"

namespace mrnav::lab::detail {
namespace {

/// Fractions of a physics step below which a time counts as on the step.
constexpr double kStepEpsilon = 1e-6;
/// Look-back kept beyond the longest interval between two lab events [s].
constexpr double kHistoryMargin = 1.0;

/// Violations as ConfigError lists them ("dotted.key: message").
using Errors = std::vector<std::string>;

/// `node[key]` of a map node (undefined when absent); a non-map, non-null node is a violation.
YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path, Errors& out) {
  if (!node.IsDefined() || node.IsNull()) {
    return YAML::Node(YAML::NodeType::Undefined);
  }
  if (!node.IsMap()) {
    out.push_back(path + ": must be a map");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return node[key];
}

/// Loads the config section `node` (at dotted `path`) into `value` when present.
template <class T>
void sectionInto(const YAML::Node& node, const std::string& path, T& value, Errors& out) {
  if (!node.IsDefined()) {
    return;
  }
  try {
    value = core::loadConfig<T>(node, path);
  } catch (const core::ConfigError& e) {
    out.insert(out.end(), e.violations().begin(), e.violations().end());
  }
}

/// Loads the scalar `node` into `value` when present.
template <class T>
void scalarInto(const YAML::Node& node, const std::string& path, const char* type, T& value, Errors& out) {
  if (!node.IsDefined() || node.IsNull()) {
    return;
  }
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    out.push_back(path + ": must be a " + type);
  }
}

double boundingRadius(const geometry::AlignedBox& box) { return 0.5 * box.size().norm(); }

}  // namespace

RigidBodyLabConfig rigidBodyLabConfig(const scenario::Scenario& scenario) {
  RigidBodyLabConfig config;
  const auto section = scenario.extensions.find("stack");
  if (section == scenario.extensions.end()) {
    return config;
  }
  Errors out;
  const YAML::Node& stack = section->second;
  const YAML::Node world = child(stack, "world", "stack", out);
  const YAML::Node controller = child(stack, "controller", "stack", out);
  const YAML::Node planner = child(stack, "planner", "stack", out);
  sectionInto(child(world, "rigid_body", "stack.world", out), "stack.world.rigid_body", config.rigid_body, out);
  sectionInto(child(controller, "lee", "stack.controller", out), "stack.controller.lee", config.lee, out);
  sectionInto(child(controller, "safety", "stack.controller", out), "stack.controller.safety", config.safety,
              out);
  scalarInto(child(controller, "sbc", "stack.controller", out), "stack.controller.sbc", "bool", config.sbc, out);
  scalarInto(child(planner, "projection_tolerance_m", "stack.planner", out), "stack.planner.projection_tolerance_m",
             "number", config.projection_tolerance_m, out);
  if (!(config.projection_tolerance_m > 0.0)) {
    out.push_back("stack.planner.projection_tolerance_m: must be > 0, got " +
                  std::to_string(config.projection_tolerance_m));
  }
  if (!out.empty()) {
    throw core::ConfigError(out);
  }
  return config;
}

struct RigidBodyMotion::Impl {
  Impl(const scenario::Scenario& scenario, const scenario::RunSetup& world,
       const std::vector<Motion>& refs)
      : config(rigidBodyLabConfig(scenario)),
        references(refs),
        n(world.robots.size()),
        sbc(config.safety) {
    sim::DynamicsSetup setup;
    setup.kind = sim::DynamicsKind::kRigidBody;
    setup.rigid_body = config.rigid_body;
    dynamics = sim::makeDynamics(setup, scenario, world);
    step_s = config.rigid_body.step_s;
    control_every = std::max<std::int64_t>(
        1, std::llround(1.0 / (config.lee.rate_hz * step_s)));
    for (std::size_t i = 0; i < n; ++i) {
      controllers.emplace_back(config.rigid_body.vehicleOf(i), config.lee);
      shapes.push_back(world.robots[i].task.shape);
      radii.push_back(boundingRadius(world.robots[i].task.shape));
    }
    histories.assign(n, planning::PlanHistory());
    if (config.sbc && world.obstacles) {
      for (const geometry::AlignedBox& box : sim::mergedObstacles(*world.obstacles)) {
        const std::vector<control::SbcNeighbour> spheres =
            control::coveringSpheres(box.min(), box.max());
        static_spheres.insert(static_spheres.end(), spheres.begin(), spheres.end());
      }
    }
    double longest = scenario.replanning_period;
    longest = std::max(longest, scenario.simulation.asynchrony.period_max);
    capacity = static_cast<std::int64_t>(std::ceil((longest + kHistoryMargin) / step_s)) + 2;
    ring_position.assign(static_cast<std::size_t>(capacity) * n, Vector3::Zero());
    ring_velocity.assign(static_cast<std::size_t>(capacity) * n, Vector3::Zero());
    store();
  }

  [[nodiscard]] std::size_t slot(std::int64_t k, std::size_t i) const {
    return static_cast<std::size_t>(k % capacity) * n + i;
  }

  /// Records the bodies' state at the current step.
  void store() {
    for (std::size_t i = 0; i < n; ++i) {
      const sim::RobotState s = dynamics->robot(i);
      ring_position[slot(step, i)] = s.position;
      ring_velocity[slot(step, i)] = s.velocity;
    }
  }

  /// Lee (+ SBC) for every robot at the current step, commands to the motors.
  void control() {
    const double t = static_cast<double>(step) * step_s;
    states.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      states[i] = dynamics->robot(i);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const sim::RobotState& s = states[i];
      const std::vector<Vector3> r = references[i].state(t, 2);
      control::ReferenceSample ref;
      ref.position = r[0];
      ref.velocity = r[1];
      ref.acceleration = r[2];
      const control::VehicleState vehicle{s.position, s.velocity, s.orientation, s.angular_velocity};
      const double error = (s.position - ref.position).norm();
      max_error = std::max(max_error, error);
      sum_sq_error += error * error;
      ++control_steps;
      Vector3 acceleration = controllers[i].desiredAcceleration(vehicle, ref);
      if (config.sbc) {
        const Vector3 centre = s.position + shapes[i].center();
        const control::SbcResult safe =
            sbc.filter({centre, s.velocity, radii[i]}, acceleration, neighbours(i, centre));
        acceleration = safe.acceleration;
        sbc_modified += safe.status == control::SbcStatus::kModified ? 1 : 0;
        sbc_braking += safe.status == control::SbcStatus::kBraking ? 1 : 0;
        sbc_inside += safe.inside > 0 ? 1 : 0;
      }
      const control::ControlOutput out = controllers[i].command(vehicle, acceleration, ref.yaw, ref.yaw_rate);
      sim::MotorSpeedsCommand command;
      for (int m = 0; m < 4; ++m) {
        command.speeds[static_cast<std::size_t>(m)] = out.rotor_speeds[m];
      }
      if (dynamics->command(i, command) != sim::CommandOutcome::kAccepted) {
        throw std::logic_error("rigid-body lab: the world rejected a motor command of robot " +
                               std::to_string(i));
      }
    }
  }

  /// The SBC neighbours of robot i (sphere centre `ego`): teammates at their true states and the
  /// static spheres within sensing range (as services/safe_controller selects them).
  const std::vector<control::SbcNeighbour>& neighbours(std::size_t i, const Vector3& ego) {
    near.clear();
    const double reach = config.safety.sensing_range + config.safety.margin + radii[i];
    for (std::size_t j = 0; j < n; ++j) {
      const Vector3 centre = states[j].position + shapes[j].center();
      if (j != i && (centre - ego).norm() - radii[j] <= reach) {
        near.push_back({control::NeighbourKind::kTeammate, centre, states[j].velocity, radii[j], 0.0});
      }
    }
    for (const control::SbcNeighbour& s : static_spheres) {
      if ((s.position - ego).norm() - s.radius <= reach) {
        near.push_back(s);
      }
    }
    return near;
  }

  /// Steps until the world is at step `target` or later.
  void advanceTo(std::int64_t target) {
    while (step < target) {
      if (step % control_every == 0) {
        control();
      }
      ++step;
      dynamics->advanceTo(static_cast<double>(step) * step_s);
      store();
    }
  }

  /// The two steps around t and the weight of the later one; advances the world as needed.
  struct Bracket {
    std::int64_t lo{0};
    std::int64_t hi{0};
    double w{0.0};
  };
  Bracket bracket(double t) {
    if (!std::isfinite(t)) {
      throw std::invalid_argument("rigid-body lab: non-finite query time");
    }
    const double s = t / step_s;
    Bracket b;
    b.lo = static_cast<std::int64_t>(std::floor(s + kStepEpsilon));
    const double frac = s - static_cast<double>(b.lo);
    b.hi = frac > kStepEpsilon ? b.lo + 1 : b.lo;
    b.w = frac > kStepEpsilon ? frac : 0.0;
    advanceTo(b.hi);
    if (b.lo < 0 || b.lo <= step - capacity) {
      throw std::logic_error("rigid-body lab: state at t = " + std::to_string(t) +
                             " s is no longer kept (world at " +
                             std::to_string(static_cast<double>(step) * step_s) + " s)");
    }
    return b;
  }

  Vector3 positionAt(const Bracket& b, std::size_t i) const {
    return (1.0 - b.w) * ring_position[slot(b.lo, i)] + b.w * ring_position[slot(b.hi, i)];
  }
  Vector3 velocityAt(const Bracket& b, std::size_t i) const {
    return (1.0 - b.w) * ring_velocity[slot(b.lo, i)] + b.w * ring_velocity[slot(b.hi, i)];
  }

  RigidBodyLabConfig config;
  const std::vector<Motion>& references;
  std::size_t n;
  std::unique_ptr<sim::Dynamics> dynamics;
  double step_s{0.001};
  std::int64_t control_every{10};
  std::int64_t step{0};
  std::vector<control::LeeController> controllers;
  control::SafetyBarrierFilter sbc;
  std::vector<geometry::AlignedBox> shapes;
  std::vector<double> radii;
  std::vector<control::SbcNeighbour> static_spheres;
  std::vector<planning::PlanHistory> histories;
  std::vector<sim::RobotState> states;
  std::vector<control::SbcNeighbour> near;
  std::int64_t capacity{0};
  std::vector<Vector3> ring_position;
  std::vector<Vector3> ring_velocity;
  Points positions;
  Points velocities;
  std::uint64_t control_steps{0};
  double max_error{0.0};
  double sum_sq_error{0.0};
  std::uint64_t sbc_modified{0};
  std::uint64_t sbc_braking{0};
  std::uint64_t sbc_inside{0};
  std::uint64_t open_loop{0};
  std::uint64_t closed_loop{0};
};

RigidBodyMotion::RigidBodyMotion(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                                 const std::vector<Motion>& references)
    : impl_(std::make_unique<Impl>(scenario, world, references)) {}

RigidBodyMotion::~RigidBodyMotion() = default;

const Points& RigidBodyMotion::positionsAt(double t) {
  const Impl::Bracket b = impl_->bracket(t);
  impl_->positions.resize(impl_->n);
  for (std::size_t i = 0; i < impl_->n; ++i) {
    impl_->positions[i] = impl_->positionAt(b, i);
  }
  return impl_->positions;
}

const Points& RigidBodyMotion::velocitiesAt(double t) {
  const Impl::Bracket b = impl_->bracket(t);
  impl_->velocities.resize(impl_->n);
  for (std::size_t i = 0; i < impl_->n; ++i) {
    impl_->velocities[i] = impl_->velocityAt(b, i);
  }
  return impl_->velocities;
}

Vector3 RigidBodyMotion::position(std::size_t i, double t) {
  return impl_->positionAt(impl_->bracket(t), i);
}

planning::ProjectedState RigidBodyMotion::plannerState(std::size_t i, double sensed, double start,
                                                       int continuity) {
  const Impl::Bracket b = impl_->bracket(sensed);
  const planning::MeasuredState odometry{sensed, impl_->positionAt(b, i), impl_->velocityAt(b, i)};
  planning::ProjectedState projected = impl_->histories.at(i).project(
      odometry, start, continuity, impl_->config.projection_tolerance_m);
  ++(projected.projection == planning::Projection::kOpenLoop ? impl_->open_loop : impl_->closed_loop);
  return projected;
}

void RigidBodyMotion::planned(std::size_t i, const splines::PiecewiseBezier& trajectory, double start) {
  impl_->histories.at(i).add(
      planning::TimedTrajectory{start, 0, trajectory, trajectory.maxDerivativeNormBound(1)});
}

RigidBodyRunStats RigidBodyMotion::stats() const {
  RigidBodyRunStats s;
  s.used = true;
  s.physics_steps = static_cast<std::uint64_t>(impl_->step);
  s.control_steps = impl_->control_steps;
  s.max_tracking_error_m = impl_->max_error;
  s.rms_tracking_error_m = impl_->control_steps > 0
                               ? std::sqrt(impl_->sum_sq_error / static_cast<double>(impl_->control_steps))
                               : 0.0;
  s.sbc_modified = impl_->sbc_modified;
  s.sbc_braking = impl_->sbc_braking;
  s.sbc_inside = impl_->sbc_inside;
  s.open_loop_projections = impl_->open_loop;
  s.closed_loop_projections = impl_->closed_loop;
  return s;
}

}  // namespace mrnav::lab::detail
