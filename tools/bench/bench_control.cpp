// Controller and safety filter benchmarks (docs/results/control.md):
//   BM_SbcStep/N        one safe-controller step (Lee desired acceleration, SBC with N
//                       neighbours, attitude loop and allocation) with the default solver.
//   BM_SbcSolvers/N/S   the same step with solver S = 0 active_set, 1 mrnav_ipm,
//                       2 alglib_dense_ipm (the comparison behind the default).
//   BM_LeeFigureEight/V Lee tracking of a figure-eight with peak speed V m/s on the reference
//                       rigid-body model (control/reference_model.hpp), counters in metres.
//   BM_LeeStep          Lee response to a 1 m step in x on the same model.
#include "control/lee_controller.hpp"
#include "control_references.hpp"
#include "control/reference_model.hpp"
#include "control/sbc.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using mrnav::Vector3;
namespace control = mrnav::control;

constexpr double kRadius = 0.25;

const char* solverName(int index) {
  switch (index) {
    case 1:
      return "mrnav_ipm";
    case 2:
      return "alglib_dense_ipm";
    default:
      return "active_set";
  }
}

/// A robot flying at 1.5 m/s through N neighbours scattered in a 6 m cube around it: teammates,
/// static and dynamic obstacles in turn, none inside D_s, about half of them approaching.
struct Scene {
  control::VehicleState state;
  control::ReferenceSample reference;
  std::vector<control::SbcNeighbour> neighbours;
};

Scene makeScene(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> vel(-1.0, 1.0);
  Scene s;
  s.state.position = Vector3(0, 0, 2);
  s.state.velocity = Vector3(1.5, 0, 0);
  s.state.orientation = Eigen::AngleAxisd(0.1, Vector3::UnitY());
  s.reference.position = Vector3(0.1, 0.05, 2);
  s.reference.velocity = Vector3(1.6, 0, 0);
  while (static_cast<int>(s.neighbours.size()) < n) {
    const Vector3 p = s.state.position + Vector3(pos(rng), pos(rng), pos(rng));
    if ((p - s.state.position).norm() < 2 * kRadius + 0.6) {
      continue;
    }
    const auto kind = static_cast<control::NeighbourKind>(s.neighbours.size() % 3);
    const Vector3 v = kind == control::NeighbourKind::kStaticObstacle ? Vector3::Zero()
                                                                       : Vector3(vel(rng), vel(rng), vel(rng));
    s.neighbours.push_back({kind, p, v, kRadius, 0.0});
  }
  return s;
}

void sbcStep(benchmark::State& state, int n, const control::SbcConfig& cfg) {
  const control::QuadrotorParams params;
  const control::LeeController lee(params, control::ControllerConfig{});
  const control::SafetyBarrierFilter sbc(cfg);
  std::vector<Scene> scenes;
  for (unsigned seed = 0; seed < 64; ++seed) {
    scenes.push_back(makeScene(n, seed));
  }
  std::size_t k = 0;
  double rows = 0;
  double active = 0;
  double modified = 0;
  double braking = 0;
  for (auto _ : state) {
    const Scene& s = scenes[k++ % scenes.size()];
    const Vector3 desired = lee.desiredAcceleration(s.state, s.reference);
    const control::SbcResult safe = sbc.filter({s.state.position, s.state.velocity, kRadius}, desired, s.neighbours);
    const control::ControlOutput out = lee.command(s.state, safe.acceleration, s.reference.yaw);
    benchmark::DoNotOptimize(out.rotor_speeds);
    rows += safe.rows;
    active += safe.active_rows;
    modified += safe.status == control::SbcStatus::kModified ? 1 : 0;
    braking += safe.status == control::SbcStatus::kBraking ? 1 : 0;
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["rows"] = rows / iterations;
  state.counters["active_rows"] = active / iterations;
  state.counters["modified_fraction"] = modified / iterations;
  state.counters["braking_fraction"] = braking / iterations;
  state.SetLabel(cfg.solver);
}
void BM_SbcStep(benchmark::State& state) {
  sbcStep(state, static_cast<int>(state.range(0)), control::SbcConfig{});
}
BENCHMARK(BM_SbcStep)->Arg(1)->Arg(8)->Arg(30)->ArgName("N")->Unit(benchmark::kMicrosecond);

void BM_SbcSolvers(benchmark::State& state) {
  control::SbcConfig cfg;
  cfg.solver = solverName(static_cast<int>(state.range(1)));
  sbcStep(state, static_cast<int>(state.range(0)), cfg);
}
BENCHMARK(BM_SbcSolvers)
    ->ArgsProduct({{1, 8, 30}, {0, 1, 2}})
    ->ArgNames({"N", "solver"})
    ->Unit(benchmark::kMicrosecond);

using mrnav::bench::figureEight;

void BM_LeeFigureEight(benchmark::State& state) {
  const double speed = static_cast<double>(state.range(0));
  const control::QuadrotorParams params;
  const control::LeeController lee(params, control::ControllerConfig{});
  const control::QuadrotorReferenceModel model(params);
  const double period = mrnav::bench::figureEightLap(speed);
  control::TrackingStatistics stats;
  for (auto _ : state) {
    // Start at rest at the first reference point; one lap to settle, errors over the second.
    control::RigidBodyState s = model.hover(figureEight(0.0, speed).position);
    const control::ReferenceFunction ref = [&](double t) { return figureEight(t, speed); };
    stats = control::flyClosedLoop(lee, model, s, ref, 2 * period, 1e-3, period);
    benchmark::DoNotOptimize(stats);
  }
  state.counters["rms_error_m"] = stats.rms_error;
  state.counters["max_error_m"] = stats.max_error;
  state.counters["lap_s"] = period;
}
BENCHMARK(BM_LeeFigureEight)->Arg(1)->Arg(2)->Arg(4)->ArgName("speed")->Unit(benchmark::kMillisecond);

void BM_LeeStep(benchmark::State& state) {
  const control::QuadrotorParams params;
  const control::LeeController lee(params, control::ControllerConfig{});
  const control::QuadrotorReferenceModel model(params);
  const Vector3 goal(1, 0, 2);
  double rms = 0;
  double overshoot = 0;
  double settle = 0;
  double max_altitude_error = 0;
  for (auto _ : state) {
    control::RigidBodyState s = model.hover(Vector3(0, 0, 2));
    control::ReferenceSample ref;
    ref.position = goal;
    const double dt = 1.0 / lee.config().rate_hz;
    double sum_sq = 0;
    int steps = 0;
    overshoot = 0;
    settle = 0;
    max_altitude_error = 0;
    for (double t = 0; t < 5.0; t += dt, ++steps) {
      const double e = (s.position - goal).norm();
      sum_sq += e * e;
      overshoot = std::max(overshoot, s.position.x() - goal.x());
      max_altitude_error = std::max(max_altitude_error, std::abs(s.position.z() - goal.z()));
      if (e > 0.02) {
        settle = t + dt;
      }
      const control::ControlOutput out = lee.compute(s.vehicle(), ref);
      for (int i = 0; i < 10; ++i) {
        model.step(s, out.rotor_speeds, dt / 10);
      }
    }
    rms = std::sqrt(sum_sq / steps);
    benchmark::DoNotOptimize(rms);
  }
  state.counters["rms_error_m"] = rms;
  state.counters["overshoot_m"] = overshoot;
  state.counters["settle_2cm_s"] = settle;
  state.counters["max_altitude_error_m"] = max_altitude_error;
}
BENCHMARK(BM_LeeStep)->Unit(benchmark::kMillisecond);

}  // namespace
