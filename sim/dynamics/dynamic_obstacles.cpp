#include "dynamics/dynamic_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics/state_json.hpp"
#include "prediction/behavior_models.hpp"

namespace mrnav::sim {
namespace {

constexpr double kTimeEpsilon = 1e-9;

Vector3 uniformIn(std::mt19937_64& rng, const Vector3& lo, const Vector3& hi) {
  Vector3 v;
  for (int a = 0; a < 3; ++a) {
    v[a] = std::uniform_real_distribution<double>(lo[a], std::nextafter(hi[a], hi[a] + 1.0))(rng);
  }
  return v;
}

Vector3 unitDirection(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (;;) {
    const Vector3 v(normal(rng), normal(rng), normal(rng));
    if (v.norm() > 1e-9) {
      return v.normalized();
    }
  }
}

}  // namespace

ObstacleSwarm::ObstacleSwarm(const DynamicObstaclesConfig& config, std::uint64_t seed, const Points& robot_positions)
    : config_(config), rng_(seed + static_cast<std::uint64_t>(static_cast<std::int64_t>(config.seed_offset))) {
  core::validateConfig(config_, "dynamic_obstacles");
  const Points at_rest(robot_positions.size(), Vector3::Zero());
  const std::shared_ptr<const planning::InteractionModel> shared_interaction =
      config_.repulsion_strength != 0.0 ? std::make_shared<prediction::RepulsiveInteraction>(config_.repulsion_strength)
                                       : nullptr;
  for (int i = 0; i < config_.count; ++i) {
    ObstacleState s;
    s.id = static_cast<std::uint32_t>(i);
    const Vector3 size = uniformIn(rng_, config_.size_min, config_.size_max);
    s.shape = geometry::AlignedBox(-size / 2.0, size / 2.0);
    s.position = uniformIn(rng_, config_.spawn.min, config_.spawn.max);
    const std::string& kind = config_.movements[std::uniform_int_distribution<std::size_t>(
        0, config_.movements.size() - 1)(rng_)];
    // Per-obstacle speed and strength ranges draw only when configured, so the stream (and the
    // obstacles of a seed) stay the same for fixed values.
    const double speed = config_.desired_speed_max > config_.desired_speed
                             ? std::uniform_real_distribution<double>(config_.desired_speed,
                                                                      config_.desired_speed_max)(rng_)
                             : config_.desired_speed;
    Agent agent;
    if (kind == "goal_attractive") {
      agent.movement = std::make_shared<prediction::GoalAttractiveMovement>(
          uniformIn(rng_, config_.goals.min, config_.goals.max), speed);
    } else if (kind == "constant_velocity") {
      agent.movement = std::make_shared<prediction::ConstantVelocityMovement>(unitDirection(rng_) * speed);
    } else {
      agent.movement = std::make_shared<prediction::RotatingMovement>(
          uniformIn(rng_, config_.rotation_centers.min, config_.rotation_centers.max), speed);
    }
    agent.interaction = shared_interaction;
    if (config_.repulsion_strength_max != 0.0 && config_.repulsion_strength_max > config_.repulsion_strength) {
      agent.interaction = std::make_shared<prediction::RepulsiveInteraction>(
          std::uniform_real_distribution<double>(config_.repulsion_strength,
                                                 config_.repulsion_strength_max)(rng_));
    }
    states_.push_back(s);
    agents_.push_back(std::move(agent));
  }
  for (std::size_t i = 0; i < states_.size(); ++i) {
    decide(i, 0.0, robot_positions, at_rest);
  }
}

void ObstacleSwarm::decide(std::size_t i, double t, const Points& robot_positions, const Points& robot_velocities) {
  Agent& agent = agents_[i];
  Vector3 v = prediction::interactWithRobots(*agent.movement, agent.interaction.get(), states_[i].position,
                                             robot_positions, robot_velocities);
  const double speed = v.norm();
  if (!std::isfinite(speed)) {
    v = Vector3::Zero();
  } else if (speed > config_.max_speed) {
    v *= config_.max_speed / speed;
  }
  states_[i].velocity = v;
  agent.next_decision =
      t + std::uniform_real_distribution<double>(config_.decision_period_min, config_.decision_period_max)(rng_);
}

void ObstacleSwarm::advanceTo(double t, const Points& robot_positions, const Points& robot_velocities) {
  if (!(t >= time_)) {
    throw std::invalid_argument("ObstacleSwarm::advanceTo: time must not decrease");
  }
  for (std::size_t i = 0; i < states_.size(); ++i) {
    double cursor = time_;
    while (agents_[i].next_decision <= t + kTimeEpsilon) {
      const double at = std::max(cursor, agents_[i].next_decision);
      states_[i].position += states_[i].velocity * (at - cursor);
      cursor = at;
      decide(i, at, robot_positions, robot_velocities);
    }
    states_[i].position += states_[i].velocity * (t - cursor);
  }
  time_ = t;
}

double ObstacleSwarm::maxSpeed() const {
  double v = 0.0;
  for (const ObstacleState& s : states_) {
    v = std::max(v, s.velocity.norm());
  }
  return v;
}

planning::BehaviorHypothesis ObstacleSwarm::behavior(std::size_t i) const {
  const Agent& agent = agents_.at(i);
  return planning::BehaviorHypothesis{agent.movement, agent.interaction, 1.0};
}

using nlohmann::json;
using namespace state_json;

json ObstacleSwarm::saveState() const {
  std::ostringstream rng;
  rng.imbue(std::locale::classic());
  rng << rng_;
  json obstacles = json::array();
  for (std::size_t i = 0; i < states_.size(); ++i) {
    obstacles.push_back(json{{"id", states_[i].id},
                             {"position", vec(states_[i].position)},
                             {"velocity", vec(states_[i].velocity)},
                             {"next_decision_s", agents_[i].next_decision}});
  }
  return json{{"time_s", time_}, {"rng", rng.str()}, {"obstacles", obstacles}};
}

void ObstacleSwarm::restoreState(const json& state, double dynamics_time) {
  const std::string where = "dynamics.state.obstacles";
  const double t = number(state, "time_s", where);
  // (A swarm without obstacles is not advanced: its time stays 0.)
  if (!states_.empty() && std::abs(t - dynamics_time) > 1e-9) {
    throw CheckpointError(where + ".time_s: " + std::to_string(t) + " differs from the dynamics' time " +
                          std::to_string(dynamics_time));
  }
  const json& list = array(state, "obstacles", where);
  if (list.size() != states_.size()) {
    throw CheckpointError(where + ": " + std::to_string(list.size()) + " obstacles, the scenario draws " +
                          std::to_string(states_.size()));
  }
  const json& rng_text = field(state, "rng", where);
  if (!rng_text.is_string()) {
    throw CheckpointError(where + ".rng: expected the random engine state as a string");
  }
  std::mt19937_64 rng;
  std::istringstream in(rng_text.get<std::string>());
  in.imbue(std::locale::classic());
  in >> rng;
  if (in.fail()) {
    throw CheckpointError(where + ".rng: not a std::mt19937_64 state");
  }
  std::vector<ObstacleState> states = states_;
  std::vector<double> decisions(states.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (count(list[i], "id", at) != states[i].id) {
      throw CheckpointError(at + ".id: " + list[i].at("id").dump() + ", the scenario's obstacle " +
                            std::to_string(i) + " has id " + std::to_string(states[i].id));
    }
    states[i].position = vec(list[i], "position", at);
    states[i].velocity = vec(list[i], "velocity", at);
    decisions[i] = number(list[i], "next_decision_s", at);
  }
  states_ = std::move(states);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    agents_[i].next_decision = decisions[i];
  }
  rng_ = rng;
  time_ = t;
}

}  // namespace mrnav::sim
