#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "dynamics/checkpoint.hpp"
#include "dynamics/kinematic_dynamics.hpp"
#include "dynamics/rigid_body_dynamics.hpp"

namespace mrnav::sim {
namespace {

using geometry::AlignedBox;
using nlohmann::json;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
const Points kStarts{Vector3(0, 0, 2), Vector3(3, 0, 1.5), Vector3(0, 3, 0.5)};

/// Small obstacles spawned away from the robots: they move and decide with the robots' states,
/// but touch none of them.
DynamicObstaclesConfig farObstacles() {
  DynamicObstaclesConfig c;
  c.count = 4;
  c.size_min = Vector3::Constant(0.3);
  c.size_max = Vector3::Constant(0.6);
  c.spawn = scenario::BoxSpec{Vector3(20, 20, 1), Vector3(30, 30, 3)};
  c.goals = scenario::BoxSpec{Vector3(20, 20, 1), Vector3(30, 30, 3)};
  c.decision_period_min = 0.2;
  c.decision_period_max = 0.6;
  return c;
}

RigidBodyDynamics makeWorld(std::size_t robots = kStarts.size()) {
  std::vector<RigidBodyRobot> list;
  for (std::size_t i = 0; i < robots; ++i) {
    list.push_back(RigidBodyRobot{kStarts[i], kShape, control::QuadrotorParams{}});
  }
  StaticScene scene;
  scene.boxes.push_back(AlignedBox(Vector3(5, 5, 0), Vector3(6, 6, 3)));
  scene.floor = true;
  scene.floor_z = 0.0;
  const Points starts(kStarts.begin(), kStarts.begin() + static_cast<std::ptrdiff_t>(robots));
  return RigidBodyDynamics(RigidBodyConfig{}, std::move(list), scene,
                           ObstacleSwarm(farObstacles(), 5, starts));
}

/// The same commands whatever the world: every 10 ms robots 0 and 1 get speeds varying with time
/// (they climb, tilt and turn); robot 2 gets none after t = 0.5 s, so it times out, ramps down
/// to the safe descent and lands on the floor.
void drive(RigidBodyDynamics& d, double until) {
  const double hover = hoverSpeed(control::QuadrotorParams{});
  while (d.time() < until - 1e-9) {
    const double t = d.time();
    for (std::size_t i = 0; i < 2; ++i) {
      const double s = std::sin(3.0 * t + double(i));
      const RotorSpeeds w{hover * (1.0 + 0.01 * s), hover * (1.0 - 0.004 * s),
                          hover * (1.0 + 0.006 * s), hover * (1.0 + 0.002 * s)};
      ASSERT_EQ(d.command(i, MotorSpeedsCommand{w}), CommandOutcome::kAccepted);
    }
    if (t < 0.5 && d.robotCount() > 2) {
      ASSERT_EQ(d.command(2, MotorSpeedsCommand{RotorSpeeds{hover, hover, hover, hover}}),
                CommandOutcome::kAccepted);
    }
    d.advanceTo(t + 0.01);
  }
}

/// Largest difference of any state component of robot i.
double difference(const RigidBodyDynamics& a, const RigidBodyDynamics& b, std::size_t i) {
  const RobotState x = a.robot(i);
  const RobotState y = b.robot(i);
  double d = std::max({(x.position - y.position).cwiseAbs().maxCoeff(),
                       (x.velocity - y.velocity).cwiseAbs().maxCoeff(),
                       (x.angular_velocity - y.angular_velocity).cwiseAbs().maxCoeff(),
                       (x.orientation.coeffs() - y.orientation.coeffs()).cwiseAbs().maxCoeff()});
  for (std::size_t k = 0; k < 4; ++k) {
    d = std::max(d, std::abs(a.motorSpeeds(i)[k] - b.motorSpeeds(i)[k]));
  }
  return d;
}

void expectIdentical(const RigidBodyDynamics& a, const RigidBodyDynamics& b, std::size_t robots) {
  ASSERT_EQ(a.steps(), b.steps());
  ASSERT_EQ(a.time(), b.time());
  for (std::size_t i = 0; i < robots; ++i) {
    const RobotState x = a.robot(i);
    const RobotState y = b.robot(i);
    EXPECT_EQ(x.position, y.position) << "robot " << i;
    EXPECT_EQ(x.velocity, y.velocity) << "robot " << i;
    EXPECT_EQ(x.acceleration, y.acceleration) << "robot " << i;
    EXPECT_EQ(x.orientation.coeffs(), y.orientation.coeffs()) << "robot " << i;
    EXPECT_EQ(x.angular_velocity, y.angular_velocity) << "robot " << i;
    EXPECT_EQ(a.motorSpeeds(i), b.motorSpeeds(i)) << "robot " << i;
    EXPECT_EQ(a.commandsTimedOut(i), b.commandsTimedOut(i)) << "robot " << i;
  }
  ASSERT_EQ(a.obstacles().size(), b.obstacles().size());
  for (std::size_t k = 0; k < a.obstacles().size(); ++k) {
    EXPECT_EQ(a.obstacles()[k].position, b.obstacles()[k].position) << "obstacle " << k;
    EXPECT_EQ(a.obstacles()[k].velocity, b.obstacles()[k].velocity) << "obstacle " << k;
  }
  EXPECT_EQ(a.counters().accepted, b.counters().accepted);
  EXPECT_EQ(a.counters().command_timeouts, b.counters().command_timeouts);
  EXPECT_EQ(a.counters().command_resumes, b.counters().command_resumes);
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mrnav_rb_checkpoint_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// Two robots in free flight (no contact): a world restored from the file into a freshly built
/// world continues bit-identically, through the obstacles' later random decisions.
TEST(RigidBodyCheckpoint, FreeFlightContinuesBitIdentically) {
  RigidBodyDynamics original = makeWorld(2);
  drive(original, 1.3);
  const std::string path = tempPath("flight.json");
  writeCheckpointFile(path, json{{"dynamics", original.saveState()}});
  RigidBodyDynamics restored = makeWorld(2);
  restored.restoreState(readCheckpointFile(path).at("dynamics"));
  std::filesystem::remove(path);
  expectIdentical(original, restored, 2);
  drive(original, 4.0);
  drive(restored, 4.0);
  expectIdentical(original, restored, 2);
  EXPECT_GT(original.robot(0).angular_velocity.norm(), 1e-3);  // the test flies, not hovers
}

/// Robot 2 is saved mid-ramp of its safe descent: the restored world finishes the ramp from the
/// same point, times no robot out again, and lands it as the original does.
TEST(RigidBodyCheckpoint, CommandTimeoutAndRampContinue) {
  RigidBodyDynamics original = makeWorld();
  drive(original, 0.8);
  ASSERT_TRUE(original.commandsTimedOut(2));
  ASSERT_EQ(original.counters().command_timeouts, 1u);
  RigidBodyDynamics restored = makeWorld();
  restored.restoreState(json::parse(original.saveState().dump()));
  EXPECT_TRUE(restored.commandsTimedOut(2));
  EXPECT_TRUE(restored.takeNotices().empty());
  drive(original, 1.0);
  drive(restored, 1.0);
  expectIdentical(original, restored, kStarts.size());
  EXPECT_EQ(restored.counters().command_timeouts, 1u);
}

/// Bullet keeps contact manifolds (with the solver's warm-start impulses) from step to step; a
/// checkpoint does not hold them, so a world restored while a robot rests on the floor starts
/// that contact afresh. The free robots stay bit-identical; the resting robot differs by less
/// than 1e-5 (m, m/s, rad/s, unit quaternion, rad/s of the motors) over the next 2 s (measured:
/// 6.6e-7, docs/physics.md "Checkpoints").
TEST(RigidBodyCheckpoint, RestingContactContinuesWithinTolerance) {
  RigidBodyDynamics original = makeWorld();
  drive(original, 3.0);
  ASSERT_LT(original.robot(2).position.z(), 0.2);  // on the floor
  ASSERT_LT(original.robot(2).velocity.norm(), 0.05);
  RigidBodyDynamics restored = makeWorld();
  restored.restoreState(original.saveState());
  double worst = 0.0;
  while (original.time() < 5.0 - 1e-9) {
    drive(original, original.time() + 0.1);
    drive(restored, restored.time() + 0.1);
    worst = std::max(worst, difference(original, restored, 2));
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_EQ(difference(original, restored, i), 0.0)
          << "robot " << i << " at t = " << original.time();
    }
  }
  EXPECT_GT(worst, 0.0);  // if Bullet ever restores contacts exactly, say so in docs/physics.md
  EXPECT_LT(worst, 1e-5);
  std::cout << "resting contact: largest difference " << worst << '\n';
}

TEST(RigidBodyCheckpoint, RejectsMismatchedOrCorruptStatesAndKeepsTheState) {
  RigidBodyDynamics original = makeWorld();
  drive(original, 0.8);
  const json state = original.saveState();

  RigidBodyDynamics fewer = makeWorld(2);
  EXPECT_THROW(fewer.restoreState(state), CheckpointError);
  KinematicDynamics kinematic(kStarts);
  EXPECT_THROW(kinematic.restoreState(state), CheckpointError);
  RigidBodyDynamics target = makeWorld();
  EXPECT_THROW(target.restoreState(kinematic.saveState()), CheckpointError);

  auto expectRejected = [&](const json& bad, const std::string& needle) {
    try {
      target.restoreState(bad);
      ADD_FAILURE() << "accepted a state with " << needle;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  json bad = state;
  bad["state"]["vehicles"].erase(1);
  expectRejected(bad, "dynamics.state.vehicles");
  bad = state;
  bad["robot_count"] = 2;
  expectRejected(bad, "dynamics.robot_count");
  bad = state;
  bad["state"]["step_s"] = 0.002;
  expectRejected(bad, "dynamics.state.step_s");
  bad = state;
  bad["state"]["steps"] = -5;
  expectRejected(bad, "dynamics.state.steps");
  bad = state;
  bad["state"]["vehicles"][0]["basis"][0] = 2.0;
  expectRejected(bad, "dynamics.state.vehicles[0].basis");
  bad = state;
  bad["state"]["vehicles"][1]["linear_velocity"][2] = nullptr;  // what NaN becomes in JSON
  expectRejected(bad, "dynamics.state.vehicles[1].linear_velocity");
  bad = state;
  bad["state"]["vehicles"][2]["motor_speeds"][3] = -1.0;
  expectRejected(bad, "dynamics.state.vehicles[2].motor_speeds");
  bad = state;
  bad["state"]["vehicles"][2].erase("descending");
  expectRejected(bad, "dynamics.state.vehicles[2].descending");
  bad = state;
  bad["state"]["vehicles"][0]["last_command_s"] = 99.0;
  expectRejected(bad, "dynamics.state.vehicles[0]");
  bad = state;
  bad["state"]["obstacles"]["obstacles"].erase(0);
  expectRejected(bad, "dynamics.state.obstacles");
  bad = state;
  bad["state"]["obstacles"]["time_s"] = 0.3;
  expectRejected(bad, "dynamics.state.obstacles.time_s");
  bad = state;
  bad["counters"].erase("command_timeouts");
  expectRejected(bad, "dynamics.counters.command_timeouts");
  // Nothing of a failed restore is applied.
  expectIdentical(makeWorld(), target, kStarts.size());
  EXPECT_EQ(target.steps(), 0);
}

}  // namespace
}  // namespace mrnav::sim
