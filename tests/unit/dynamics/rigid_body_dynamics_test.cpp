#include "dynamics/rigid_body_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mrnav::sim {
namespace {

using geometry::AlignedBox;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));

RigidBodyRobot robotAt(const Vector3& start, control::QuadrotorParams params = {}) {
  return RigidBodyRobot{start, kShape, params};
}

RotorSpeeds hover(const control::QuadrotorParams& p = {}) {
  const double w = hoverSpeed(p);
  return RotorSpeeds{w, w, w, w};
}

/// Advances in 10 ms periods, commanding `speeds` (when given) before each.
void run(RigidBodyDynamics& d, double until, const std::vector<RotorSpeeds>* speeds) {
  while (d.time() < until - 1e-9) {
    if (speeds != nullptr) {
      for (std::size_t i = 0; i < speeds->size(); ++i) {
        ASSERT_EQ(d.command(i, MotorSpeedsCommand{(*speeds)[i]}), CommandOutcome::kAccepted);
      }
    }
    d.advanceTo(d.time() + 0.01);
  }
}

TEST(RigidBodyDynamics, HoverSpeedsKeepTheBodyInPlace) {
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(1, 2, 2.5))}, StaticScene{});
  const std::vector<RotorSpeeds> speeds{hover()};
  run(d, 3.0, &speeds);
  EXPECT_EQ(d.steps(), 3000);
  const RobotState s = d.robot(0);
  EXPECT_LT((s.position - Vector3(1, 2, 2.5)).norm(), 1e-6);
  EXPECT_LT(s.velocity.norm(), 1e-6);
  EXPECT_LT(s.angular_velocity.norm(), 1e-9);
  EXPECT_NEAR(std::abs(s.orientation.w()), 1.0, 1e-12);
  EXPECT_EQ(d.counters().command_timeouts, 0u);
}

TEST(RigidBodyDynamics, HeterogeneousVehiclesHoverAtTheirOwnSpeeds) {
  control::QuadrotorParams heavy;
  heavy.mass = 1.5;
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(0, 0, 2)), robotAt(Vector3(3, 0, 2), heavy)},
                      StaticScene{});
  const std::vector<RotorSpeeds> speeds{hover(), hover(heavy)};
  run(d, 2.0, &speeds);
  EXPECT_LT((d.robot(0).position - Vector3(0, 0, 2)).norm(), 1e-6);
  EXPECT_LT((d.robot(1).position - Vector3(3, 0, 2)).norm(), 1e-6);
  EXPECT_GT(hoverSpeed(heavy), hoverSpeed(control::QuadrotorParams{}) + 100.0);
}

TEST(RigidBodyDynamics, ExtraThrustAcceleratesUpAndDifferentialThrustTilts) {
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(0, 0, 2)), robotAt(Vector3(5, 0, 2))}, StaticScene{});
  RotorSpeeds up = hover();
  for (double& w : up) {
    w *= 1.05;
  }
  RotorSpeeds pitch = hover();
  pitch[0] += 5.0;  // front faster: nose up (negative pitch about body y)
  pitch[2] -= 5.0;
  const std::vector<RotorSpeeds> speeds{up, pitch};
  run(d, 0.3, &speeds);
  // Net acceleration (1.05^2 - 1) g once the motors have caught up (about tau_up later).
  const control::QuadrotorParams p;
  const double a = (1.05 * 1.05 - 1.0) * p.gravity;
  const double t = 0.3 - p.motor_time_constant_up;
  EXPECT_NEAR(d.robot(0).velocity.z(), a * t, 0.01 * a * t);
  EXPECT_NEAR(d.robot(0).position.z(), 2.0 + 0.5 * a * t * t, 0.002);
  EXPECT_NEAR(d.robot(0).acceleration.z(), a, 0.01 * a);
  EXPECT_LT(d.robot(1).angular_velocity.y(), -0.1);
}

TEST(RigidBodyDynamics, MotorsLagBehindACommandStep) {
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(0, 0, 2))}, StaticScene{});
  const control::QuadrotorParams p;
  const double w0 = hoverSpeed(p);
  d.command(0, MotorSpeedsCommand{{600, 600, 600, 600}});
  d.advanceTo(0.012);  // 12 fixed steps of 1 ms
  EXPECT_NEAR(d.motorSpeeds(0)[0], 600.0 + (w0 - 600.0) * std::exp(-0.012 / p.motor_time_constant_up), 1e-9);
  d.command(0, MotorSpeedsCommand{{100, 100, 100, 100}});
  const double w1 = d.motorSpeeds(0)[1];
  d.advanceTo(0.032);
  EXPECT_NEAR(d.motorSpeeds(0)[1], 100.0 + (w1 - 100.0) * std::exp(-0.020 / p.motor_time_constant_down), 1e-9);
}

TEST(RigidBodyDynamics, MissingCommandsRampDownToTheSafeDescent) {
  RigidBodyConfig c;
  c.command_timeout_s = 0.1;
  c.ramp_down_s = 0.5;
  c.descent_thrust_ratio = 0.9;
  StaticScene scene;
  scene.floor = true;
  scene.floor_z = 0.0;
  RigidBodyDynamics d(c, {robotAt(Vector3(0, 0, 1.0))}, scene);
  const control::QuadrotorParams p;
  d.command(0, MotorSpeedsCommand{hover()});
  d.advanceTo(0.1);
  EXPECT_FALSE(d.commandsTimedOut(0));
  d.advanceTo(0.11);
  ASSERT_TRUE(d.commandsTimedOut(0));
  const auto notices = d.takeNotices();
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0].kind, DynamicsNotice::Kind::kCommandTimeout);
  EXPECT_NEAR(notices[0].time, 0.101, 1e-9);
  EXPECT_EQ(d.counters().command_timeouts, 1u);
  d.advanceTo(1.0);
  const double descent = std::sqrt(0.9 * p.mass * p.gravity / (4.0 * p.thrust_coefficient));
  EXPECT_NEAR(d.motorSpeeds(0)[0], descent, 0.5);
  EXPECT_LT(d.robot(0).velocity.z(), -0.05);
  // It never holds the last command: it ends on the floor, still at the descent speeds.
  d.advanceTo(6.0);
  EXPECT_NEAR(d.robot(0).position.z(), 0.1, 0.01);
  EXPECT_NEAR(d.motorSpeeds(0)[3], descent, 1e-6);
  // Commands resume.
  d.command(0, MotorSpeedsCommand{hover()});
  EXPECT_FALSE(d.commandsTimedOut(0));
  EXPECT_EQ(d.counters().command_resumes, 1u);
}

TEST(RigidBodyDynamics, StaticBoxesStopAFallingBody) {
  StaticScene scene;
  scene.boxes.push_back(AlignedBox(Vector3(-1, -1, 0), Vector3(1, 1, 1)));
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(0, 0, 2))}, scene);
  const std::vector<RotorSpeeds> off{RotorSpeeds{0, 0, 0, 0}};
  run(d, 3.0, &off);
  EXPECT_NEAR(d.robot(0).position.z(), 1.1, 0.01);
  EXPECT_LT(d.robot(0).velocity.norm(), 0.05);
}

TEST(RigidBodyDynamics, RejectsBadMotorCommands) {
  RigidBodyDynamics d(RigidBodyConfig{}, {robotAt(Vector3(0, 0, 2))}, StaticScene{});
  EXPECT_EQ(d.command(0, MotorSpeedsCommand{{1, std::nan(""), 1, 1}}), CommandOutcome::kInvalid);
  EXPECT_EQ(d.command(0, MotorSpeedsCommand{{1, -1, 1, 1}}), CommandOutcome::kInvalid);
  EXPECT_EQ(d.command(3, MotorSpeedsCommand{}), CommandOutcome::kInvalid);
  EXPECT_EQ(d.command(0, splines::TimedTrajectory{}), CommandOutcome::kWrongKind);
  RigidBodyConfig bad;
  bad.step_s = 0.0;
  EXPECT_THROW(RigidBodyDynamics(bad, {robotAt(Vector3::Zero())}, StaticScene{}), core::ConfigError);
}

/// Three robots with asymmetric commands among dynamic obstacles and a box, 1.5 s.
std::vector<RobotState> scriptedRun(std::uint64_t seed) {
  DynamicObstaclesConfig obstacles;
  obstacles.count = 30;
  obstacles.spawn = scenario::BoxSpec{Vector3(-3, -3, 0), Vector3(3, 3, 4)};
  obstacles.size_min = Vector3::Constant(0.3);
  obstacles.size_max = Vector3::Constant(1.0);
  obstacles.desired_speed = 1.0;
  const Points starts{Vector3(0, 0, 2), Vector3(1, 0, 2), Vector3(0, 1, 2)};
  StaticScene scene;
  scene.boxes.push_back(AlignedBox(Vector3(1.5, -1, 0), Vector3(2, 1, 3)));
  scene.floor = true;
  std::vector<RigidBodyRobot> robots;
  for (const Vector3& s : starts) {
    robots.push_back(robotAt(s));
  }
  RigidBodyDynamics d(RigidBodyConfig{}, robots, scene, ObstacleSwarm(obstacles, seed, starts));
  for (int k = 0; k < 150; ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      RotorSpeeds w = hover();
      w[i] += 3.0 * std::sin(0.1 * k + double(i));
      w[(i + 1) % 4] += 2.0;
      d.command(i, MotorSpeedsCommand{w});
    }
    d.advanceTo(0.01 * (k + 1));
  }
  std::vector<RobotState> out;
  for (std::size_t i = 0; i < 3; ++i) {
    out.push_back(d.robot(i));
  }
  for (const ObstacleState& o : d.obstacles()) {
    RobotState s;
    s.position = o.position;
    s.velocity = o.velocity;
    out.push_back(s);
  }
  return out;
}

TEST(RigidBodyDynamics, SameSeedGivesBitIdenticalStates) {
  const auto a = scriptedRun(11);
  const auto b = scriptedRun(11);
  const auto c = scriptedRun(12);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << i;
    EXPECT_EQ(a[i].velocity, b[i].velocity) << i;
    EXPECT_EQ(a[i].orientation.coeffs(), b[i].orientation.coeffs()) << i;
    EXPECT_EQ(a[i].angular_velocity, b[i].angular_velocity) << i;
    differs = differs || a[i].position != c[i].position;
  }
  EXPECT_TRUE(differs) << "another seed must draw other obstacles";
  EXPECT_GT((a[0].position - Vector3(0, 0, 2)).norm(), 1e-3) << "the scripted commands move the robots";
}

}  // namespace
}  // namespace mrnav::sim
