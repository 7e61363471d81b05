// Behaviour prediction benchmark (Sec. 6.4.1.2): the three predictors fitted to the histories of
// one and of 25 dynamic obstacles. The obstacles are randomised as in Sec. 6.4.1.4 (models drawn
// among goal attractive, constant velocity and rotating; goals in box A, rotation centres in
// [-0.5, 0.5]^2 x [0, 6] m; desired speed in [0.5, 1] m/s, repulsion in [0.2, 0.5], the ranges of
// Tables 6.2-6.3), they interact with one robot crossing the forest at 2 m/s, and are sensed at
// 10 Hz with position / velocity noise of 0.05 m and 0.1 m/s. Each obstacle holds a full history
// of K = PredictorConfig::history_length observations. Seed 17.

#include "prediction/behavior_models.hpp"
#include "prediction/behavior_predictor.hpp"
#include "prediction/predictor_fits.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

namespace {

using mrnav::Vector3;
namespace pred = mrnav::prediction;

constexpr int kObstacles = 25;
constexpr double kSensingPeriod = 0.1;  // [s]

struct Scene {
  std::vector<std::vector<pred::Observation>> histories;  // one per obstacle
  std::vector<std::size_t> true_model;  // index of the generating model in Prediction::behaviors
  std::vector<pred::FitInput> inputs;   // the histories laid out for the fits
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const auto in_box = [&](const Vector3& lo, const Vector3& hi) {
      return Vector3(lo.x() + unit(rng) * (hi.x() - lo.x()), lo.y() + unit(rng) * (hi.y() - lo.y()),
                     lo.z() + unit(rng) * (hi.z() - lo.z()));
    };
    const Vector3 a_min(-12, -12, -2);
    const Vector3 a_max(12, 12, 6);
    const int samples = pred::PredictorConfig{}.history_length;
    for (std::uint32_t id = 0; id < kObstacles; ++id) {
      const double speed = 0.5 + 0.5 * unit(rng);
      const double strength = 0.2 + 0.3 * unit(rng);
      std::unique_ptr<mrnav::planning::MovementModel> movement;
      const double pick = unit(rng);
      out.true_model.push_back(pick < 1.0 / 3.0 ? 0 : pick < 2.0 / 3.0 ? 1 : 2);
      if (pick < 1.0 / 3.0) {
        movement = std::make_unique<pred::GoalAttractiveMovement>(in_box(a_min, a_max), speed);
      } else if (pick < 2.0 / 3.0) {
        movement = std::make_unique<pred::ConstantVelocityMovement>(
            Vector3(gauss(rng), gauss(rng), gauss(rng)).normalized() * speed);
      } else {
        movement = std::make_unique<pred::RotatingMovement>(in_box(Vector3(-0.5, -0.5, 0), Vector3(0.5, 0.5, 6)), speed);
      }
      const pred::RepulsiveInteraction interaction(strength);
      Vector3 p = in_box(a_min, a_max);
      std::vector<pred::Observation> history;
      Vector3 robot(-4.0, 0, 2.5);
      const Vector3 robot_velocity(2.0, 0, 0);
      for (int k = 0; k < samples; ++k) {
        const Vector3 v = interaction.velocity(p, movement->desiredVelocity(p), robot, robot_velocity);
        pred::Observation o;
        o.t = k * kSensingPeriod;
        o.obstacle_position = p + 0.05 * Vector3(gauss(rng), gauss(rng), gauss(rng));
        o.obstacle_velocity = v + 0.1 * Vector3(gauss(rng), gauss(rng), gauss(rng));
        o.robot_position = robot;
        o.robot_velocity = robot_velocity;
        history.push_back(o);
        p += v * kSensingPeriod;
        robot += robot_velocity * kSensingPeriod;
      }
      out.inputs.push_back(pred::makeFitInput(history));
      out.histories.push_back(std::move(history));
    }
    return out;
  }();
  return s;
}

// A predictor holding the scene's histories, with the benchmark's arguments: refinement_rounds
// and heading_goal_candidate (0 / 1). {0, 0} is the text's estimators.
pred::BehaviorPredictor predictorFor(const Scene& s, const benchmark::State& state) {
  pred::PredictorConfig config;
  config.refinement_rounds = static_cast<int>(state.range(0));
  config.heading_goal_candidate = state.range(1) != 0;
  pred::BehaviorPredictor predictor(config);
  for (std::uint32_t id = 0; id < s.histories.size(); ++id) {
    for (const pred::Observation& o : s.histories[id]) {
      predictor.observe(id, o);
    }
  }
  return predictor;
}

// All three fits and the probabilities for one obstacle (cycling through the 25).
void BM_PredictOneObstacle(benchmark::State& state) {
  const Scene& s = scene();
  const pred::BehaviorPredictor predictor = predictorFor(s, state);
  std::uint32_t id = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(predictor.predict(id));
    id = (id + 1) % kObstacles;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PredictOneObstacle)->ArgNames({"rounds", "heading"})->Args({0, 0})->Args({0, 1})->Args({2, 1})->Unit(benchmark::kMicrosecond);

// Every obstacle of the scene, as a robot does once per sensing period. Counters (not timed):
// `true_most_likely`, the fraction of obstacles whose generating model has the highest
// probability, and `true_error`, the mean E_j of the generating model's hypothesis [m/s].
void BM_PredictAllObstacles(benchmark::State& state) {
  const Scene& s = scene();
  const pred::BehaviorPredictor predictor = predictorFor(s, state);
  for (auto _ : state) {
    for (std::uint32_t id = 0; id < kObstacles; ++id) {
      benchmark::DoNotOptimize(predictor.predict(id));
    }
  }
  state.SetItemsProcessed(state.iterations() * kObstacles);
  int correct = 0;
  double error = 0.0;
  for (std::uint32_t id = 0; id < kObstacles; ++id) {
    const pred::Prediction p = predictor.predict(id);
    std::size_t best = 0;
    for (std::size_t j = 1; j < p.behaviors.size(); ++j) {
      best = p.behaviors[j].probability > p.behaviors[best].probability ? j : best;
    }
    correct += best == s.true_model[id] ? 1 : 0;
    error += p.errors.at(s.true_model[id]);
  }
  state.counters["obstacles"] = kObstacles;
  state.counters["true_most_likely"] = static_cast<double>(correct) / kObstacles;
  state.counters["true_error"] = error / kObstacles;
}
BENCHMARK(BM_PredictAllObstacles)->ArgNames({"rounds", "heading"})->Args({0, 0})->Args({0, 1})->Args({2, 1})->Unit(benchmark::kMicrosecond);

// One predictor each, cycling through the 25 obstacles' laid-out histories.
template <class Fit>
void runFit(benchmark::State& state, Fit fit) {
  const Scene& s = scene();
  const pred::PredictorConfig config;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fit(s.inputs[i], config));
    i = (i + 1) % s.inputs.size();
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_FitGoalAttractive(benchmark::State& state) { runFit(state, pred::fitGoalAttractiveRepulsive); }
void BM_FitConstantVelocity(benchmark::State& state) { runFit(state, pred::fitConstantVelocityRepulsive); }
void BM_FitRotating(benchmark::State& state) { runFit(state, pred::fitRotatingRepulsive); }
BENCHMARK(BM_FitGoalAttractive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FitConstantVelocity)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FitRotating)->Unit(benchmark::kMicrosecond);

}  // namespace
