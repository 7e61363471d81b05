// World dynamics benchmark (docs/results/control.md, section "World step"):
//   BM_WorldStep/D   one fixed 1 ms step of the rigid-body world (sim::RigidBodyDynamics): 8
//                    Hummingbird quadrotors on the Table 4.3 experiment 3 forest map
//                    (deploy/scenarios/rlss/table4_3_exp3.yaml, seed 0, voxels merged into
//                    static boxes) with D dynamic obstacles (Sec. 6.4.1.4 draw); every robot gets
//                    a fresh motor command each step. Counter real_time_factor = simulated
//                    seconds per CPU second on one core.
//   BM_LeeFigureEightBullet/V, BM_LeeStepBullet
//                    the Lee controller (SBC off) flying one Hummingbird on the Bullet world
//                    (sim::RigidBodyDynamics, 1 ms physics step, 100 Hz control, odometry = the
//                    body's state at the control instant): BM_LeeFigureEight / BM_LeeStep of
//                    bench_control.cpp on the stack's dynamics instead of the reference model.
#include "control/lee_controller.hpp"
#include "control_references.hpp"
#include "dynamics/box_merge.hpp"
#include "dynamics/make_dynamics.hpp"
#include "dynamics/motor_model.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

namespace {

namespace sim = mrnav::sim;
namespace scenario = mrnav::scenario;
namespace control = mrnav::control;
using mrnav::Vector3;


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

/// One Hummingbird at rest at `start` in an empty rigid-body world (workspace [-6, 6]^2 x [0, 5] m,
/// floor at z = 0).
std::unique_ptr<sim::Dynamics> singleQuadrotor(const Vector3& start) {
  scenario::Scenario s;
  s.workspace = {Vector3(-6, -6, 0), Vector3(6, 6, 5)};
  s.robots.formation = scenario::FormationKind::kList;
  s.robots.list = {{start, start + Vector3(1, 0, 0)}};
  const scenario::RunSetup run = scenario::drawRun(s, s.seed);
  sim::DynamicsSetup setup;
  setup.kind = sim::DynamicsKind::kRigidBody;
  return sim::makeDynamics(setup, s, run);
}

struct BulletTracking {
  double rms{0.0};
  double max{0.0};
  double max_altitude_error{0.0};
  double overshoot_x{0.0};
  double settle_2cm_s{0.0};
};

/// Flies `reference` for `duration` s with the Lee controller at its rate on the Bullet world;
/// errors |p - p_ref| at the control instants from `skip` s on.
BulletTracking flyOnBullet(const std::function<control::ReferenceSample(double)>& reference, double duration,
                           double skip) {
  const control::QuadrotorParams params;
  const control::LeeController lee(params, control::ControllerConfig{});
  const std::unique_ptr<sim::Dynamics> world = singleQuadrotor(reference(0.0).position);
  const double dt = 1.0 / lee.config().rate_hz;
  BulletTracking out;
  double sum_sq = 0.0;
  int samples = 0;
  for (int k = 0; double(k) * dt < duration; ++k) {
    const double t = double(k) * dt;
    const sim::RobotState& r = world->robot(0);
    const control::ReferenceSample ref = reference(t);
    if (t >= skip - 1e-9) {
      const double e = (r.position - ref.position).norm();
      sum_sq += e * e;
      ++samples;
      out.max = std::max(out.max, e);
      out.max_altitude_error = std::max(out.max_altitude_error, std::abs(r.position.z() - ref.position.z()));
      out.overshoot_x = std::max(out.overshoot_x, r.position.x() - ref.position.x());
      if (e > 0.02) {
        out.settle_2cm_s = t + dt;
      }
    }
    control::VehicleState v;
    v.position = r.position;
    v.velocity = r.velocity;
    v.orientation = r.orientation;
    v.angular_velocity = r.angular_velocity;
    const control::ControlOutput c = lee.compute(v, ref);
    world->command(0, sim::MotorSpeedsCommand{{c.rotor_speeds[0], c.rotor_speeds[1], c.rotor_speeds[2],
                                               c.rotor_speeds[3]}});
    world->advanceTo(t + dt);
  }
  out.rms = samples > 0 ? std::sqrt(sum_sq / samples) : 0.0;
  return out;
}

void BM_LeeFigureEightBullet(benchmark::State& state) {
  const double speed = static_cast<double>(state.range(0));
  const double period = mrnav::bench::figureEightLap(speed);
  BulletTracking result;
  for (auto _ : state) {
    // One lap to settle, errors over the second.
    result = flyOnBullet([speed](double t) { return mrnav::bench::figureEight(t, speed); }, 2 * period, period);
    benchmark::DoNotOptimize(result);
  }
  state.counters["rms_error_m"] = result.rms;
  state.counters["max_error_m"] = result.max;
  state.counters["lap_s"] = period;
}
BENCHMARK(BM_LeeFigureEightBullet)->Arg(1)->Arg(2)->Arg(4)->ArgName("speed")->Unit(benchmark::kMillisecond);

void BM_LeeStepBullet(benchmark::State& state) {
  BulletTracking result;
  for (auto _ : state) {
    // Hover at (0, 0, 2) for the first control step, then the reference jumps to (1, 0, 2).
    result = flyOnBullet(
        [](double t) {
          control::ReferenceSample s;
          s.position = t > 0.0 ? Vector3(1, 0, 2) : Vector3(0, 0, 2);
          return s;
        },
        5.0, 0.01);
    benchmark::DoNotOptimize(result);
  }
  state.counters["rms_error_m"] = result.rms;
  state.counters["overshoot_m"] = result.overshoot_x;
  state.counters["settle_2cm_s"] = result.settle_2cm_s;
  state.counters["max_altitude_error_m"] = result.max_altitude_error;
}
BENCHMARK(BM_LeeStepBullet)->Unit(benchmark::kMillisecond);

}  // namespace
