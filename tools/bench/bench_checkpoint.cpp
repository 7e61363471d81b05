// World checkpoint benchmark (docs/faults.md, "A restarted world"; docs/physics.md,
// "Checkpoints"): the rigid-body world of BM_WorldStep (8 Hummingbirds on the Table 4.3
// experiment 3 forest, seed 0) with D dynamic obstacles, flown 1 s, then
//   BM_WorldCheckpointWrite/D  Dynamics::saveState + sim::writeCheckpointFile (JSON text to a
//                              temporary file, renamed over the checkpoint): what the world
//                              process does every stack.world.checkpoint_period_s.
//   BM_WorldCheckpointResume/D sim::readCheckpointFile + Dynamics::restoreState into a freshly
//                              built world (the world build itself excluded): what a restarted
//                              world does once.
// Counter bytes = size of the checkpoint file.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "dynamics/checkpoint.hpp"
#include "dynamics/make_dynamics.hpp"
#include "dynamics/motor_model.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"

namespace {

namespace sim = mrnav::sim;
namespace scenario = mrnav::scenario;

struct FlownWorld {
  scenario::Scenario s;
  scenario::RunSetup run;
  sim::DynamicsSetup setup;
  std::unique_ptr<sim::Dynamics> world;
};

FlownWorld flownWorld(int obstacles) {
  FlownWorld f;
  f.s = scenario::loadScenarioFile(
      std::string(MRNAV_SOURCE_DIR) + "/deploy/scenarios/rlss/table4_3_exp3.yaml", {},
      {"robots.circle.count=8"});
  f.run = scenario::drawRun(f.s, f.s.seed);
  f.setup.kind = sim::DynamicsKind::kRigidBody;
  f.setup.dynamic_obstacles.count = obstacles;
  f.world = sim::makeDynamics(f.setup, f.s, f.run);
  const double hover = sim::hoverSpeed(f.setup.rigid_body.vehicle);
  for (int k = 1; k <= 100; ++k) {
    for (std::size_t i = 0; i < f.world->robotCount(); ++i) {
      const double w = hover * (1.0 + 0.01 * std::sin(0.02 * double(k) + double(i)));
      f.world->command(i, sim::MotorSpeedsCommand{{w, hover, w, hover}});
    }
    f.world->advanceTo(double(k) * 0.01);
  }
  return f;
}

std::string checkpointPath() {
  return (std::filesystem::temp_directory_path() /
          ("mrnav_bench_checkpoint_" + std::to_string(::getpid()) + ".json"))
      .string();
}

void BM_WorldCheckpointWrite(benchmark::State& state) {
  const FlownWorld f = flownWorld(static_cast<int>(state.range(0)));
  const std::string path = checkpointPath();
  for (auto _ : state) {
    sim::writeCheckpointFile(path, nlohmann::json{{"dynamics", f.world->saveState()}});
  }
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WorldCheckpointWrite)->Arg(0)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_WorldCheckpointResume(benchmark::State& state) {
  const FlownWorld f = flownWorld(static_cast<int>(state.range(0)));
  const std::string path = checkpointPath();
  sim::writeCheckpointFile(path, nlohmann::json{{"dynamics", f.world->saveState()}});
  std::unique_ptr<sim::Dynamics> fresh;
  for (auto _ : state) {
    state.PauseTiming();
    fresh = sim::makeDynamics(f.setup, f.s, f.run);  // (the previous world is destroyed here)
    state.ResumeTiming();
    fresh->restoreState(sim::readCheckpointFile(path).at("dynamics"));
    benchmark::DoNotOptimize(fresh->time());
  }
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WorldCheckpointResume)->Arg(0)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
