// DREAM planning benchmark (Ch. 6): one plan() of a robot entering a random forest (Sec.
// 6.4.1.4: 15 m radius, 6 m trees of radius 0.5 m, 0.5 m octree, rho = 0.1 as in Table 6.16
// exp. 94) with 15 dynamic obstacles of random 1-4 m box shapes in the box A of Sec. 6.4.1.4,
// each with three behaviour hypotheses (goal attractive, constant velocity, rotating; the
// repulsive interaction model, f in [0.2, 0.5], s in [0.5, 1.0] m/s, probabilities 1/3). The
// robot (0.25 m cube, c = 2, gamma = 10 m/s, 15 m/s^2 as in Sec. 6.4.2.1) flies at 3 m/s
// along its desired straight line. Counters: search expansions, QP size and the stage times.
//
//   BM_DreamPlan: the dissertation's T_search = 75 ms (the search usually spends its budget).
//   BM_DreamPlanFixedBudget: 1000 expansions and no time limit (machine-independent work).
//   BM_DreamPlanDenseIpm: the same with ALGLIB's dense IPM instead of the default sparse IPM.

#include "map/generators.hpp"
#include "planning/dream/dream_planner.hpp"
#include "prediction/behavior_models.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

namespace {

using mrnav::Vector3;
using mrnav::geometry::AlignedBox;
namespace planning = mrnav::planning;
namespace dream = mrnav::planning::dream;
namespace prediction = mrnav::prediction;

constexpr int kObstacles = 15;

struct Scene {
  mrnav::map::ObstacleMap map{0.5};
  planning::RobotTask task;
  planning::Snapshot snapshot;
};

const Scene& scene() {
  static const Scene scene_ = [] {
    Scene out;
    const Vector3 start(-14.0, 0.0, 2.5);
    const Vector3 goal(21.5, 0.0, 2.5);
    mrnav::map::ForestConfig forest;
    forest.workspace_min = Vector3(-25, -25, 0);
    forest.workspace_max = Vector3(25, 25, 6);
    forest.forest_radius = 15.0;
    forest.density = 0.1;
    forest.tree_radius = 0.5;
    forest.tree_height = 6.0;
    forest.keep_out.push_back({start, 1.0});
    forest.keep_out.push_back({goal, 1.0});
    out.map = mrnav::map::generateForest(forest, 94);

    out.task.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.25));
    out.task.workspace = AlignedBox(forest.workspace_min, forest.workspace_max);
    out.task.continuity = 2;
    out.task.max_derivative = {10.0, 15.0};
    // Desired trajectory at a third of gamma~_1 (Sec. 6.4.2.1).
    const double duration = (goal - start).norm() / (5.0 / 3.0);
    out.task.desired = mrnav::splines::PiecewiseBezier(
        {mrnav::splines::Bezier(mrnav::Points{start, goal}, duration)});

    out.snapshot.time = 0.0;
    out.snapshot.state = {start, Vector3(3.0, 0.0, 0.0), Vector3::Zero()};
    out.snapshot.obstacles = &out.map;
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> size(1.0, 4.0);
    std::uniform_real_distribution<double> ax(-12.0, 12.0);
    std::uniform_real_distribution<double> az(-2.0, 6.0);
    std::uniform_real_distribution<double> speed(0.5, 1.0);
    std::uniform_real_distribution<double> repulsion(0.2, 0.5);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int j = 0; j < kObstacles; ++j) {
      planning::DynamicObstacle o;
      o.id = static_cast<std::uint32_t>(j);
      o.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3(size(rng), size(rng), size(rng)));
      o.position = Vector3(ax(rng), ax(rng), az(rng));
      const double v = speed(rng);
      const Vector3 direction = Vector3(normal(rng), normal(rng), normal(rng)).normalized();
      o.velocity = direction * v;
      const auto interaction = std::make_shared<prediction::RepulsiveInteraction>(repulsion(rng));
      o.behaviors.push_back({std::make_shared<prediction::GoalAttractiveMovement>(
                                 Vector3(ax(rng), ax(rng), az(rng)), v),
                             interaction, 1.0 / 3.0});
      o.behaviors.push_back(
          {std::make_shared<prediction::ConstantVelocityMovement>(o.velocity), interaction, 1.0 / 3.0});
      o.behaviors.push_back(
          {std::make_shared<prediction::RotatingMovement>(Vector3(0.0, 0.0, 3.0), v), interaction,
           1.0 / 3.0});
      out.snapshot.dynamic_obstacles.push_back(o);
    }
    return out;
  }();
  return scene_;
}

void run(benchmark::State& state, const dream::DreamConfig& config) {
  const Scene& s = scene();
  dream::DreamPlanner planner(s.task, config);
  double expansions = 0;
  double search_s = 0;
  double qp_s = 0;
  double planes = 0;
  double variables = 0;
  double successes = 0;
  double fallbacks = 0;
  for (auto _ : state) {
    const planning::PlanResult r = planner.plan(s.snapshot);
    benchmark::DoNotOptimize(r.trajectory);
    const dream::DreamDiagnostics& d = planner.lastDiagnostics();
    expansions += d.expansions;
    planes += d.static_planes + d.dynamic_planes + d.teammate_planes;
    variables += d.qp_variables;
    successes += r.ok() ? 1 : 0;
    fallbacks += d.qp_fallback ? 1 : 0;
    for (const planning::StageTiming& t : r.stages) {
      if (t.stage == "discrete_search") {
        search_s += t.seconds;
      } else if (t.stage == "trajectory_optimization") {
        qp_s += t.seconds;
      }
    }
  }
  const auto avg = benchmark::Counter::kAvgIterations;
  state.counters["expansions"] = benchmark::Counter(expansions, avg);
  state.counters["planes"] = benchmark::Counter(planes, avg);
  state.counters["qp_vars"] = benchmark::Counter(variables, avg);
  state.counters["search_ms"] = benchmark::Counter(search_s * 1e3, avg);
  state.counters["qp_ms"] = benchmark::Counter(qp_s * 1e3, avg);
  state.counters["success"] = benchmark::Counter(successes, avg);
  state.counters["qp_fallback"] = benchmark::Counter(fallbacks, avg);
}

void BM_DreamPlan(benchmark::State& state) { run(state, dream::DreamConfig{}); }
BENCHMARK(BM_DreamPlan)->Unit(benchmark::kMillisecond);

void BM_DreamPlanFixedBudget(benchmark::State& state) {
  dream::DreamConfig config;
  config.search_time_limit = 60.0;
  config.max_expansions = 1000;
  run(state, config);
}
BENCHMARK(BM_DreamPlanFixedBudget)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The fixed-budget plan with ALGLIB's dense IPM and no fallback (docs/dream.md "Solver").
void BM_DreamPlanDenseIpm(benchmark::State& state) {
  dream::DreamConfig config;
  config.search_time_limit = 60.0;
  config.max_expansions = 1000;
  config.qp.backend = mrnav::qp::Backend::kAlglibDenseIpm;
  config.qp_fallback = false;
  run(state, config);
}
BENCHMARK(BM_DreamPlanDenseIpm)->Unit(benchmark::kMillisecond);

}  // namespace
