#include "dynamics/rigid_body_dynamics.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "dynamics/state_json.hpp"

namespace mrnav::sim {
namespace {

constexpr double kTimeEpsilon = 1e-9;

// Collision filter groups: obstacles (static and kinematic) only ever touch robots, so the
// broadphase never pairs two obstacles.
constexpr int kRobotGroup = 1;
constexpr int kStaticGroup = 2;
constexpr int kDynamicGroup = 4;

btVector3 toBullet(const Vector3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vector3 fromBullet(const btVector3& v) { return Vector3(v.x(), v.y(), v.z()); }

RotorSpeeds equalSpeeds(double w) { return RotorSpeeds{w, w, w, w}; }

}  // namespace

void RigidBodyConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(step_s > 0.0 && step_s <= 0.01, core::joinPath(path, "step_s"), "in (0, 0.01]", step_s);
  out.require(command_timeout_s > 0.0, core::joinPath(path, "command_timeout_s"), "> 0", command_timeout_s);
  out.require(ramp_down_s >= 0.0, core::joinPath(path, "ramp_down_s"), ">= 0", ramp_down_s);
  out.require(descent_thrust_ratio >= 0.0 && descent_thrust_ratio < 1.0, core::joinPath(path, "descent_thrust_ratio"),
              "in [0, 1)", descent_thrust_ratio);
  out.require(collision_margin > 0.0 && collision_margin <= 0.04, core::joinPath(path, "collision_margin"),
              "in (0, 0.04]", collision_margin);
  out.require(friction >= 0.0, core::joinPath(path, "friction"), ">= 0", friction);
  out.require(restitution >= 0.0 && restitution <= 1.0, core::joinPath(path, "restitution"), "in [0, 1]",
              restitution);
}

const control::QuadrotorParams& RigidBodyConfig::vehicleOf(std::size_t i) const {
  return vehicles.empty() ? vehicle : vehicles.at(i);
}

struct RigidBodyDynamics::Impl {
  /// A vehicle's command, safe-descent and last-step state (part of its checkpoint).
  struct Drive {
    RotorSpeeds command{};       ///< last command (or hover before the first)
    double last_command_s{0.0};  ///< time of the last command [s]
    bool descending{false};
    double descent_start_s{0.0};
    RotorSpeeds ramp_from{};
    Vector3 previous_velocity{Vector3::Zero()};
    Vector3 acceleration{Vector3::Zero()};
  };
  struct Vehicle {
    Vehicle(RigidBodyRobot r, const RotorSpeeds& initial) : robot(std::move(r)), motors(robot.params, initial) {
      drive.command = initial;
    }
    RigidBodyRobot robot;
    MotorSet motors;
    Drive drive;
    double descent_speed{0.0};
    double max_acceleration{0.0};  ///< full thrust / mass + g [m/s^2]
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btCollisionShape> child;  ///< box inside a compound when the shape is offset
    std::unique_ptr<btRigidBody> body;
  };
  struct Kinematic {
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
  };
  struct Fixed {
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
  };

  /// Bullet's default pools (4096 contact manifolds and 4096 collision algorithms, every page
  /// written at construction) cost the world process about 7 MB of resident memory. 512 of each cover the overlapping pairs of a team with its obstacles; when a pool runs
  /// out the dispatcher allocates from the heap, so the limit changes memory, not results.
  static btDefaultCollisionConstructionInfo poolSizes() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 512;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 512;
    return info;
  }

  RigidBodyConfig config;
  btDefaultCollisionConfiguration collision_config{poolSizes()};
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::vector<Vehicle> vehicles;
  std::vector<Kinematic> kinematic;
  std::vector<Fixed> fixed;
  ObstacleSwarm obstacles;
  std::int64_t steps{0};

  explicit Impl(const RigidBodyConfig& c) : config(c) { world.setGravity(btVector3(0, 0, 0)); }

  ~Impl() {
    for (Vehicle& v : vehicles) {
      world.removeRigidBody(v.body.get());
    }
    for (Kinematic& k : kinematic) {
      world.removeRigidBody(k.body.get());
    }
    for (Fixed& f : fixed) {
      world.removeRigidBody(f.body.get());
    }
  }

  [[nodiscard]] double time() const { return static_cast<double>(steps) * config.step_s; }

  void addFixed(std::unique_ptr<btCollisionShape> shape, const btTransform& pose) {
    shape->setMargin(config.collision_margin);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
    info.m_startWorldTransform = pose;
    info.m_friction = config.friction;
    info.m_restitution = config.restitution;
    Fixed f{std::move(shape), std::make_unique<btRigidBody>(info)};
    world.addRigidBody(f.body.get(), kStaticGroup, kRobotGroup);
    fixed.push_back(std::move(f));
  }

  void addVehicle(RigidBodyRobot robot) {
    const control::QuadrotorParams& p = robot.params;
    const double hover = hoverSpeed(p);
    Vehicle v(robot, equalSpeeds(hover));
    v.descent_speed = std::sqrt(config.descent_thrust_ratio * p.mass * p.gravity / (4.0 * p.thrust_coefficient));
    v.max_acceleration = 4.0 * p.thrust_coefficient * p.max_rotor_speed * p.max_rotor_speed / p.mass + p.gravity;
    const Vector3 half = robot.shape.size() / 2.0;
    const Vector3 center = robot.shape.center();
    if (center.norm() > 0.0) {
      v.child = std::make_unique<btBoxShape>(toBullet(half));
      v.child->setMargin(config.collision_margin);
      auto compound = std::make_unique<btCompoundShape>();
      btTransform offset;
      offset.setIdentity();
      offset.setOrigin(toBullet(center));
      compound->addChildShape(offset, v.child.get());
      v.shape = std::move(compound);
    } else {
      v.shape = std::make_unique<btBoxShape>(toBullet(half));
      v.shape->setMargin(config.collision_margin);
    }
    btRigidBody::btRigidBodyConstructionInfo info(p.mass, nullptr, v.shape.get(), toBullet(p.inertia_diagonal));
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(toBullet(robot.start));
    info.m_friction = config.friction;
    info.m_restitution = config.restitution;
    v.body = std::make_unique<btRigidBody>(info);
    v.body->setFlags(v.body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    v.body->setGravity(btVector3(0, 0, -p.gravity));
    v.body->setDamping(0.0, 0.0);
    v.body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(v.body.get(), kRobotGroup, kRobotGroup | kStaticGroup | kDynamicGroup);
    vehicles.push_back(std::move(v));
  }

  void addKinematic(const ObstacleState& s) {
    Kinematic k;
    k.shape = std::make_unique<btBoxShape>(toBullet(s.shape.size() / 2.0));
    k.shape->setMargin(config.collision_margin);
    k.motion = std::make_unique<btDefaultMotionState>(pose(s));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, k.motion.get(), k.shape.get());
    info.m_friction = config.friction;
    info.m_restitution = config.restitution;
    k.body = std::make_unique<btRigidBody>(info);
    k.body->setCollisionFlags(k.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    k.body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(k.body.get(), kDynamicGroup, kRobotGroup);
    kinematic.push_back(std::move(k));
  }

  static btTransform pose(const ObstacleState& s) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(toBullet(s.position + s.shape.center()));
    return t;
  }

  [[nodiscard]] RobotState state(std::size_t i) const {
    const Vehicle& v = vehicles[i];
    const btTransform& pose = v.body->getWorldTransform();
    const btQuaternion q = pose.getRotation();
    RobotState s;
    s.position = fromBullet(pose.getOrigin());
    s.velocity = fromBullet(v.body->getLinearVelocity());
    s.acceleration = v.drive.acceleration;
    s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
    s.angular_velocity = s.orientation.conjugate() * fromBullet(v.body->getAngularVelocity());
    return s;
  }
};

RigidBodyDynamics::RigidBodyDynamics(const RigidBodyConfig& config, std::vector<RigidBodyRobot> robots,
                                     const StaticScene& scene, ObstacleSwarm obstacles)
    : Dynamics(robots.size()), impl_(std::make_unique<Impl>(config)) {
  core::validateConfig(config, "rigid_body");
  if (obstacles.time() != 0.0) {
    throw std::invalid_argument("RigidBodyDynamics: the obstacle swarm must start at t = 0");
  }
  for (const geometry::AlignedBox& b : scene.boxes) {
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(toBullet(b.center()));
    impl_->addFixed(std::make_unique<btBoxShape>(toBullet(b.size() / 2.0)), pose);
  }
  if (scene.floor) {
    btTransform pose;
    pose.setIdentity();
    impl_->addFixed(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), scene.floor_z), pose);
  }
  for (RigidBodyRobot& r : robots) {
    core::validateConfig(r.params, "vehicle");
    impl_->addVehicle(std::move(r));
  }
  impl_->obstacles = std::move(obstacles);
  for (const ObstacleState& s : impl_->obstacles.states()) {
    impl_->addKinematic(s);
  }
}

RigidBodyDynamics::~RigidBodyDynamics() = default;

double RigidBodyDynamics::time() const { return impl_->time(); }

const std::vector<ObstacleState>& RigidBodyDynamics::obstacles() const { return impl_->obstacles.states(); }

double RigidBodyDynamics::speedBound(double until) const {
  const double horizon = std::max(0.0, until - time());
  double bound = impl_->obstacles.maxSpeed();
  for (const Impl::Vehicle& v : impl_->vehicles) {
    bound = std::max(bound, double(v.body->getLinearVelocity().length()) + v.max_acceleration * horizon);
  }
  return bound;
}

const RotorSpeeds& RigidBodyDynamics::motorSpeeds(std::size_t i) const { return impl_->vehicles.at(i).motors.speeds(); }

bool RigidBodyDynamics::commandsTimedOut(std::size_t i) const { return impl_->vehicles.at(i).drive.descending; }

std::int64_t RigidBodyDynamics::steps() const { return impl_->steps; }

const RigidBodyConfig& RigidBodyDynamics::config() const { return impl_->config; }

CommandOutcome RigidBodyDynamics::doCommand(std::size_t robot, RobotCommand command) {
  Impl::Vehicle& v = impl_->vehicles[robot];
  v.drive.command = std::get<MotorSpeedsCommand>(command).speeds;
  v.drive.last_command_s = time();
  if (v.drive.descending) {
    v.drive.descending = false;
    ++counters_.command_resumes;
    notify(DynamicsNotice{DynamicsNotice::Kind::kCommandResumed, robot, time()});
  }
  return CommandOutcome::kAccepted;
}

void RigidBodyDynamics::doAdvanceTo(double t) {
  Impl& m = *impl_;
  const double dt = m.config.step_s;
  Points positions(m.vehicles.size());
  Points velocities(m.vehicles.size());
  while (static_cast<double>(m.steps + 1) * dt <= t + kTimeEpsilon) {
    const double now = m.time();
    for (std::size_t i = 0; i < m.vehicles.size(); ++i) {
      Impl::Vehicle& v = m.vehicles[i];
      if (!v.drive.descending && now - v.drive.last_command_s > m.config.command_timeout_s + kTimeEpsilon) {
        v.drive.descending = true;
        v.drive.descent_start_s = now;
        v.drive.ramp_from = v.drive.command;
        ++counters_.command_timeouts;
        notify(DynamicsNotice{DynamicsNotice::Kind::kCommandTimeout, i, now});
      }
      RotorSpeeds command = v.drive.command;
      if (v.drive.descending) {
        const double s = m.config.ramp_down_s > 0.0
                             ? std::min(1.0, (now - v.drive.descent_start_s) / m.config.ramp_down_s)
                             : 1.0;
        for (std::size_t k = 0; k < command.size(); ++k) {
          command[k] = v.drive.ramp_from[k] + (v.descent_speed - v.drive.ramp_from[k]) * s;
        }
      }
      v.motors.step(command, dt);
      const btTransform& pose = v.body->getWorldTransform();
      const btMatrix3x3& rotation = pose.getBasis();
      const Vector3 body_velocity = fromBullet(v.body->getLinearVelocity() * rotation);  // R^T v
      const BodyWrench w = rotorWrench(v.robot.params, v.motors.speeds(), body_velocity);
      v.body->applyCentralForce(rotation * toBullet(w.force));
      v.body->applyTorque(rotation * toBullet(w.torque));
      positions[i] = fromBullet(pose.getOrigin());
      velocities[i] = fromBullet(v.body->getLinearVelocity());
      v.drive.previous_velocity = velocities[i];
    }
    const double next = static_cast<double>(m.steps + 1) * dt;
    if (m.obstacles.size() > 0) {
      m.obstacles.advanceTo(next, positions, velocities);
      for (std::size_t j = 0; j < m.kinematic.size(); ++j) {
        m.kinematic[j].motion->setWorldTransform(Impl::pose(m.obstacles.states()[j]));
      }
    }
    m.world.stepSimulation(dt, 1, dt);
    ++m.steps;
    for (Impl::Vehicle& v : m.vehicles) {
      v.drive.acceleration = (fromBullet(v.body->getLinearVelocity()) - v.drive.previous_velocity) / dt;
    }
  }
}

RobotState RigidBodyDynamics::doRobot(std::size_t i) const { return impl_->state(i); }

namespace {

nlohmann::json speedsJson(const RotorSpeeds& w) { return nlohmann::json::array({w[0], w[1], w[2], w[3]}); }

nlohmann::json basisJson(const btMatrix3x3& m) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.push_back(m[r][c]);
    }
  }
  return out;
}

}  // namespace

nlohmann::json RigidBodyDynamics::doSaveState() const {
  using state_json::vec;
  const Impl& m = *impl_;
  nlohmann::json vehicles = nlohmann::json::array();
  for (const Impl::Vehicle& v : m.vehicles) {
    const btTransform& pose = v.body->getWorldTransform();
    vehicles.push_back(nlohmann::json{{"origin", vec(fromBullet(pose.getOrigin()))},
                                      {"basis", basisJson(pose.getBasis())},
                                      {"linear_velocity", vec(fromBullet(v.body->getLinearVelocity()))},
                                      {"angular_velocity", vec(fromBullet(v.body->getAngularVelocity()))},
                                      {"motor_speeds", speedsJson(v.motors.speeds())},
                                      {"command", speedsJson(v.drive.command)},
                                      {"last_command_s", v.drive.last_command_s},
                                      {"descending", v.drive.descending},
                                      {"descent_start_s", v.drive.descent_start_s},
                                      {"ramp_from", speedsJson(v.drive.ramp_from)},
                                      {"previous_velocity", vec(v.drive.previous_velocity)},
                                      {"acceleration", vec(v.drive.acceleration)}});
  }
  return nlohmann::json{{"step_s", m.config.step_s},
                        {"steps", m.steps},
                        {"vehicles", vehicles},
                        {"obstacles", m.obstacles.saveState()}};
}

void RigidBodyDynamics::doRestoreState(const nlohmann::json& state) {
  using namespace state_json;
  Impl& m = *impl_;
  const std::string where = "dynamics.state";
  const double step_s = number(state, "step_s", where);
  if (step_s != m.config.step_s) {
    throw CheckpointError(where + ".step_s: " + std::to_string(step_s) + " s, this world steps " +
                          std::to_string(m.config.step_s) + " s");
  }
  const nlohmann::json& steps_json = field(state, "steps", where);
  if (!steps_json.is_number_integer() || steps_json.get<std::int64_t>() < 0) {
    throw CheckpointError(where + ".steps: expected an integer >= 0, got " + steps_json.dump());
  }
  const auto steps = steps_json.get<std::int64_t>();
  const double t = static_cast<double>(steps) * m.config.step_s;
  const nlohmann::json& list = array(state, "vehicles", where);
  if (list.size() != m.vehicles.size()) {
    throw CheckpointError(where + ".vehicles: " + std::to_string(list.size()) + " vehicles, the scenario has " +
                          std::to_string(m.vehicles.size()));
  }
  struct Saved {
    btTransform pose;
    btVector3 linear_velocity;
    btVector3 angular_velocity;
    RotorSpeeds speeds{};
    Impl::Drive drive;
  };
  std::vector<Saved> saved(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + ".vehicles[" + std::to_string(i) + "]";
    const nlohmann::json& j = list[i];
    Saved& s = saved[i];
    const std::array<double, 9> b = fixedNumbers<9>(j, "basis", at);
    const btMatrix3x3 basis(b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8]);
    const btMatrix3x3 defect = basis * basis.transpose();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        if (std::abs(defect[r][c] - (r == c ? 1.0 : 0.0)) > 1e-6 || basis.determinant() <= 0.0) {
          throw CheckpointError(at + ".basis: not a rotation matrix");
        }
      }
    }
    s.pose = btTransform(basis, toBullet(vec(j, "origin", at)));
    s.linear_velocity = toBullet(vec(j, "linear_velocity", at));
    s.angular_velocity = toBullet(vec(j, "angular_velocity", at));
    const double max_speed = m.vehicles[i].robot.params.max_rotor_speed;
    s.speeds = fixedNumbers<4>(j, "motor_speeds", at);
    s.drive.command = fixedNumbers<4>(j, "command", at);
    s.drive.ramp_from = fixedNumbers<4>(j, "ramp_from", at);
    for (double w : s.speeds) {
      if (w < 0.0 || w > max_speed) {
        throw CheckpointError(at + ".motor_speeds: " + std::to_string(w) + " rad/s outside [0, " +
                              std::to_string(max_speed) + "] of the vehicle");
      }
    }
    s.drive.last_command_s = number(j, "last_command_s", at);
    s.drive.descending = flag(j, "descending", at);
    s.drive.descent_start_s = number(j, "descent_start_s", at);
    if (s.drive.last_command_s > t + kTimeEpsilon || s.drive.descent_start_s > t + kTimeEpsilon) {
      throw CheckpointError(at + ": last_command_s or descent_start_s after the checkpoint's time " +
                            std::to_string(t));
    }
    s.drive.previous_velocity = vec(j, "previous_velocity", at);
    s.drive.acceleration = vec(j, "acceleration", at);
  }
  ObstacleSwarm obstacles = m.obstacles;
  obstacles.restoreState(field(state, "obstacles", where), t);

  // Everything read: apply.
  for (std::size_t i = 0; i < saved.size(); ++i) {
    Impl::Vehicle& v = m.vehicles[i];
    const Saved& s = saved[i];
    v.body->clearForces();
    v.body->setLinearVelocity(s.linear_velocity);
    v.body->setAngularVelocity(s.angular_velocity);
    v.body->setCenterOfMassTransform(s.pose);  // also the interpolation transform and velocities
    v.motors = MotorSet(v.robot.params, s.speeds);
    v.drive = s.drive;
  }
  m.obstacles = std::move(obstacles);
  for (std::size_t j = 0; j < m.kinematic.size(); ++j) {
    const btTransform pose = Impl::pose(m.obstacles.states()[j]);
    Impl::Kinematic& k = m.kinematic[j];
    k.motion->setWorldTransform(pose);
    k.body->setWorldTransform(pose);
    k.body->setInterpolationWorldTransform(pose);
  }
  // Contacts of the old poses are stale: drop every pair's manifold so that the next step
  // finds the contacts of the restored poses, as a world drawn afresh at these poses would.
  for (int o = 0; o < m.world.getNumCollisionObjects(); ++o) {
    btCollisionObject* object = m.world.getCollisionObjectArray()[o];
    m.world.getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(object->getBroadphaseHandle(),
                                                                            m.world.getDispatcher());
  }
  m.world.updateAabbs();
  m.steps = steps;
}

}  // namespace mrnav::sim
