#include "dynamics/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dynamics/dynamic_obstacles.hpp"
#include "dynamics/kinematic_dynamics.hpp"
#include "dynamics_test_support.hpp"

namespace mrnav::sim {
namespace {

using nlohmann::json;
using testing::straight;

const Points kStarts{Vector3(0, 0, 1), Vector3(0, 4, 1), Vector3(4, 0, 1)};

DynamicObstaclesConfig swarmConfig() {
  DynamicObstaclesConfig c;
  c.count = 6;
  c.movements = {"goal_attractive", "constant_velocity", "rotating"};
  c.decision_period_min = 0.2;
  c.decision_period_max = 0.7;
  return c;
}

KinematicDynamics makeWorld() { return KinematicDynamics(kStarts, ObstacleSwarm(swarmConfig(), 17, kStarts)); }

/// Advances with the same commands whatever the world: a robot plan every 0.5 s.
void drive(KinematicDynamics& d, double from, double to) {
  for (double t = from; t < to - 1e-9; t += 0.1) {
    d.advanceTo(t + 0.1);
    const auto step = static_cast<int>(std::lround((t + 0.1) * 10.0));
    if (step % 5 == 0) {
      for (std::size_t i = 0; i < kStarts.size(); ++i) {
        const Vector3 from_p = d.robot(i).position;
        (void)d.command(i, straight(from_p, from_p + Vector3(0.5, 0.2 * double(i), 0), 1.0, d.time() + 0.3,
                                    static_cast<std::uint64_t>(step)));
      }
    }
  }
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mrnav_checkpoint_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void expectSameState(const KinematicDynamics& a, const KinematicDynamics& b) {
  ASSERT_EQ(a.time(), b.time());
  for (std::size_t i = 0; i < kStarts.size(); ++i) {
    EXPECT_EQ(a.robot(i).position, b.robot(i).position) << "robot " << i;
    EXPECT_EQ(a.robot(i).velocity, b.robot(i).velocity) << "robot " << i;
    EXPECT_EQ(a.motion(i).pending().size(), b.motion(i).pending().size()) << "robot " << i;
  }
  ASSERT_EQ(a.obstacles().size(), b.obstacles().size());
  for (std::size_t k = 0; k < a.obstacles().size(); ++k) {
    EXPECT_EQ(a.obstacles()[k].position, b.obstacles()[k].position) << "obstacle " << k;
    EXPECT_EQ(a.obstacles()[k].velocity, b.obstacles()[k].velocity) << "obstacle " << k;
  }
  EXPECT_EQ(a.counters().accepted, b.counters().accepted);
  EXPECT_EQ(a.counters().activated, b.counters().activated);
}

TEST(WorldCheckpoint, FileRoundTripContinuesTheRunExactly) {
  KinematicDynamics original = makeWorld();
  drive(original, 0.0, 2.2);
  ASSERT_FALSE(original.motion(0).pending().empty());  // a plan queued for later is saved too
  const std::string path = tempPath("roundtrip.json");
  writeCheckpointFile(path, json{{"dynamics", original.saveState()}});
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  KinematicDynamics restored = makeWorld();
  restored.restoreState(readCheckpointFile(path).at("dynamics"));
  expectSameState(original, restored);
  // The obstacles' random decisions continue from the saved engine state: the two worlds stay
  // identical through later decisions.
  drive(original, 2.2, 6.0);
  drive(restored, 2.2, 6.0);
  expectSameState(original, restored);
  std::filesystem::remove(path);
}

TEST(WorldCheckpoint, RoundTripWithoutDynamicObstacles) {
  KinematicDynamics original(kStarts);
  drive(original, 0.0, 2.2);
  KinematicDynamics restored(kStarts);
  restored.restoreState(original.saveState());
  expectSameState(original, restored);
  drive(original, 2.2, 4.0);
  drive(restored, 2.2, 4.0);
  expectSameState(original, restored);
}

TEST(WorldCheckpoint, RejectsACheckpointOfAnotherScenarioAndKeepsTheState) {
  KinematicDynamics original = makeWorld();
  drive(original, 0.0, 1.0);
  const json state = original.saveState();

  KinematicDynamics fewer(Points{Vector3::Zero()}, ObstacleSwarm(swarmConfig(), 17, Points{Vector3::Zero()}));
  EXPECT_THROW(fewer.restoreState(state), CheckpointError);
  EXPECT_EQ(fewer.time(), 0.0);

  KinematicDynamics target = makeWorld();
  json bad = state;
  bad["state"]["obstacles"]["obstacles"].erase(0);
  EXPECT_THROW(target.restoreState(bad), CheckpointError);
  bad = state;
  bad["state"]["robots"][1]["active"]["pieces"][0]["duration"] = nullptr;  // what NaN becomes in JSON
  EXPECT_THROW(target.restoreState(bad), CheckpointError);
  bad = state;
  bad["state"]["obstacles"]["rng"] = "not an engine";
  EXPECT_THROW(target.restoreState(bad), CheckpointError);
  bad = state;
  bad["kind"] = "rigid_body";
  EXPECT_THROW(target.restoreState(bad), CheckpointError);
  bad = state;
  bad["state"]["robots"][0]["pending"][0]["pieces"] = json::array();
  EXPECT_THROW(target.restoreState(bad), CheckpointError);
  // Nothing of a failed restore is applied.
  expectSameState(makeWorld(), target);
}

TEST(WorldCheckpoint, RejectsUnreadableFiles) {
  const std::string path = tempPath("bad.json");
  EXPECT_THROW((void)readCheckpointFile(path), CheckpointError);  // missing
  {
    std::ofstream out(path);
    out << R"({"format": "mrnav-world-checkpoint", "version": 1, "dynamics": {"ti)";  // cut mid-write
  }
  EXPECT_THROW((void)readCheckpointFile(path), CheckpointError);
  {
    std::ofstream out(path);
    out << R"({"format": "something-else", "version": 1})";
  }
  EXPECT_THROW((void)readCheckpointFile(path), CheckpointError);
  {
    std::ofstream out(path);
    out << R"({"format": "mrnav-world-checkpoint", "version": 99})";
  }
  try {
    (void)readCheckpointFile(path);
    ADD_FAILURE() << "version 99 accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mrnav::sim
