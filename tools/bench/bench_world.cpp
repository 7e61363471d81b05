// World dynamics benchmark (docs/results/control.md, section "World step"):
//   BM_WorldStep/D   one fixed 1 ms step of the rigid-body world (sim::RigidBodyDynamics): 8
//                    Hummingbird quadrotors on the Table 4.3 experiment 3 forest map
//                    (deploy/scenarios/rlss/table4_3_exp3.yaml, seed 0, voxels merged into
//                    static boxes) with D dynamic obstacles (Sec. 6.4.1.4 draw); every robot gets
//                    a fresh motor command each step. Counter real_time_factor = simulated
//                    seconds per CPU second on one core.
#include "dynamics/box_merge.hpp"
#include "dynamics/make_dynamics.hpp"
#include "dynamics/motor_model.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

namespace {

namespace sim = mrnav::sim;
namespace scenario = mrnav::scenario;

void BM_WorldStep(benchmark::State& state) {
  const scenario::Scenario s = scenario::loadScenarioFile(
      std::string(MRNAV_SOURCE_DIR) + "/deploy/scenarios/rlss/table4_3_exp3.yaml", {}, {"robots.circle.count=8"});
  const scenario::RunSetup run = scenario::drawRun(s, s.seed);
  sim::DynamicsSetup setup;
  setup.kind = sim::DynamicsKind::kRigidBody;
  setup.dynamic_obstacles.count = static_cast<int>(state.range(0));
  const std::unique_ptr<sim::Dynamics> world = sim::makeDynamics(setup, s, run);
  const double dt = setup.rigid_body.step_s;
  const double hover = sim::hoverSpeed(setup.rigid_body.vehicle);
  std::int64_t k = 0;
  for (auto _ : state) {
    ++k;
    for (std::size_t i = 0; i < world->robotCount(); ++i) {
      // A slow yaw-free wobble so that bodies move and rotate.
      const double w = hover * (1.0 + 0.01 * std::sin(0.002 * double(k) + double(i)));
      world->command(i, sim::MotorSpeedsCommand{{w, hover, w, hover}});
    }
    world->advanceTo(double(k) * dt);
    benchmark::DoNotOptimize(world->robot(0).position);
  }
  state.counters["real_time_factor"] = benchmark::Counter(double(k) * dt, benchmark::Counter::kIsRate);
  state.counters["robots"] = double(world->robotCount());
  state.counters["obstacles"] = double(world->obstacles().size());
  state.counters["voxels"] = double(run.obstacles->boxes().size());
  state.counters["static_boxes"] = double(sim::mergedObstacles(*run.obstacles).size());
}
BENCHMARK(BM_WorldStep)->Arg(0)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
