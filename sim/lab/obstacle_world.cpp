#include "lab/obstacle_world.hpp"

#include <algorithm>
#include <cmath>

#include "comm/link_impairment.hpp"
#include "planning/sensed_obstacles.hpp"

namespace mrnav::lab::detail {
namespace {

/// Salts of the sensing streams (independent of the world, schedule and medium streams).
constexpr std::uint64_t kNoiseSalt = 0x5E4510;
constexpr std::uint64_t kMapSalt = 0x3A9;
/// A sensed half-extent never shrinks below this [m] (a deflation cannot invert a box).
constexpr double kMinHalfExtent = 0.005;
constexpr double kTimeEpsilon = 1e-9;

}  // namespace

prediction::PredictorConfig predictorConfig(const scenario::Scenario& scenario) {
  return scenario.sensing.predictor;
}

map::ObstacleMap imperfectMap(const map::ObstacleMap& real,
                              const std::vector<scenario::MapOperation>& operations,
                              const geometry::AlignedBox& limits, std::mt19937_64& rng) {
  map::ObstacleMap result = real;
  for (const scenario::MapOperation& op : operations) {
    for (int k = 0; k < op.repeat; ++k) {
      switch (op.kind) {
        case scenario::MapOperationKind::kIncreaseUncertainty:
          result.increaseUncertainty(rng);
          break;
        case scenario::MapOperationKind::kLeak:
          result.leakObstacles(op.probability, limits, rng);
          break;
        case scenario::MapOperationKind::kDelete:
          result.deleteObstacles(rng);
          break;
      }
    }
  }
  return result;
}

void addStateNoise(const std::vector<double>& covariance, std::mt19937_64& rng, Vector3& position,
                   Vector3& velocity) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int a = 0; a < 3; ++a) {
    const double c = covariance.at(static_cast<std::size_t>(a));
    if (c > 0.0) {
      position[a] += std::sqrt(c) * normal(rng);
    }
  }
  for (int a = 0; a < 3; ++a) {
    const double c = covariance.at(static_cast<std::size_t>(a + 3));
    if (c > 0.0) {
      velocity[a] += std::sqrt(c) * normal(rng);
    }
  }
}

ObstacleWorld::ObstacleWorld(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                             planning::DynamicObstacleInput input,
                             const prediction::PredictorConfig& predictor)
    : sensing_(scenario.sensing),
      input_(input),
      speed_cap_(scenario.dynamic_obstacles.max_speed),
      noise_(comm::mixSeed(world.seed + static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                            scenario.sensing.seed_offset)),
                           kNoiseSalt)) {
  core::validateConfig(sensing_, "sensing");
  Points starts;
  for (const scenario::RobotSetup& r : world.robots) {
    starts.push_back(r.start);
  }
  swarm_ = sim::ObstacleSwarm(scenario.dynamic_obstacles, world.seed, starts);
  planner_map_ = world.obstacles.get();
  if (!sensing_.static_map.empty() && world.obstacles != nullptr) {
    std::mt19937_64 map_rng(comm::mixSeed(
        world.seed + static_cast<std::uint64_t>(static_cast<std::int64_t>(sensing_.seed_offset)),
        kMapSalt));
    imperfect_ = std::make_shared<const map::ObstacleMap>(
        imperfectMap(*world.obstacles, sensing_.static_map,
                     geometry::AlignedBox(scenario.workspace.min, scenario.workspace.max), map_rng));
    planner_map_ = imperfect_.get();
  }
  const std::size_t n = world.robots.size();
  shape_offsets_.assign(n, std::vector<Vector3>(swarm_.size(), Vector3::Zero()));
  if (sensing_.shape_noise_std > 0.0) {
    std::normal_distribution<double> normal(0.0, sensing_.shape_noise_std);
    for (auto& per_robot : shape_offsets_) {
      for (Vector3& offset : per_robot) {
        for (int a = 0; a < 3; ++a) {
          offset[a] = normal(noise_);
        }
      }
    }
  }
  if (input_ == planning::DynamicObstacleInput::kPredicted && active()) {
    predictors_.assign(n, prediction::BehaviorPredictor(predictor));
  }
  boxes_.reserve(swarm_.size());
  for (const sim::ObstacleState& s : swarm_.states()) {
    boxes_.push_back(s.shape.translated(s.position));
  }
}

void ObstacleWorld::advanceTo(double t, const Points& robot_positions, const Points& robot_velocities) {
  if (!active()) {
    return;
  }
  // Observations at k / rate use the state of the first advance at or after the instant.
  const double period = 1.0 / sensing_.rate;
  const bool observe = !predictors_.empty() &&
                       static_cast<double>(next_observation_) * period <= t + kTimeEpsilon;
  if (t > swarm_.time()) {
    swarm_.advanceTo(t, robot_positions, robot_velocities);
  }
  boxes_.clear();
  for (const sim::ObstacleState& s : swarm_.states()) {
    boxes_.push_back(s.shape.translated(s.position));
  }
  if (observe) {
    observeAll(t, robot_positions, robot_velocities);
    while (static_cast<double>(next_observation_) * period <= t + kTimeEpsilon) {
      ++next_observation_;
    }
  }
}

void ObstacleWorld::observeAll(double t, const Points& robot_positions, const Points& robot_velocities) {
  const std::vector<sim::ObstacleState>& states = swarm_.states();
  for (std::size_t i = 0; i < predictors_.size(); ++i) {
    for (const sim::ObstacleState& s : states) {
      prediction::Observation o;
      o.t = t;
      o.obstacle_position = s.position;
      o.obstacle_velocity = s.velocity;
      addStateNoise(sensing_.noise_covariance, noise_, o.obstacle_position, o.obstacle_velocity);
      o.robot_position = robot_positions.at(i);
      o.robot_velocity = robot_velocities.at(i);
      if (predictors_[i].observe(s.id, o)) {
        ++observations_;
      } else {
        ++rejected_;
      }
    }
  }
}

void ObstacleWorld::sense(std::size_t robot, planning::Snapshot& snapshot) {
  const std::vector<sim::ObstacleState>& states = swarm_.states();
  std::vector<planning::SensedObstacleState> sensed;
  sensed.reserve(states.size());
  for (std::size_t j = 0; j < states.size(); ++j) {
    const sim::ObstacleState& s = states[j];
    Vector3 position = s.position;
    Vector3 velocity = s.velocity;
    addStateNoise(sensing_.noise_covariance, noise_, position, velocity);
    const Vector3 half = (s.shape.max() - s.shape.min()) / 2.0 + shape_offsets_.at(robot).at(j) +
                         Vector3::Constant(sensing_.obstacle_inflation);
    const Vector3 center = (s.shape.max() + s.shape.min()) / 2.0;
    const Vector3 sensed_half = half.cwiseMax(Vector3::Constant(kMinHalfExtent));
    sensed.push_back(planning::SensedObstacleState{
        s.id, geometry::AlignedBox(center - sensed_half, center + sensed_half), position, velocity});
  }
  planning::addSensedObstacles(
      input_, sensed,
      [this, robot](std::uint32_t id) { return predictors_.at(robot).predict(id).behaviors; }, snapshot);
}

}  // namespace mrnav::lab::detail
