#pragma once
/// Simulated dynamic obstacles (Sec. 6.4.1.2 and 6.4.1.4): axis-aligned boxes that move by a
/// behaviour model - a goal attractive, constant velocity or rotating movement model plus the
/// repulsive interaction model run for every robot and averaged - re-deciding their velocity
/// every decision period drawn from [decision_period_min, decision_period_max]. Both dynamics
/// own one swarm; the rigid-body dynamics mirror it as Bullet kinematic bodies. docs/physics.md.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/config.hpp"
#include "dynamics/dynamics.hpp"
#include "planning/planner.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::sim {

/// `stack.world.dynamic_obstacles` and the lab's `dynamic_obstacles`: how the obstacles are
/// drawn (Sec. 6.4.1.4 randomisation), defined with the scenario sections.
using DynamicObstaclesConfig = scenario::DynamicObstaclesConfig;

/// The obstacles of one run. Regular value type; deterministic for a seed.
class ObstacleSwarm {
 public:
  /// No obstacles.
  ObstacleSwarm() = default;
  /// Draws `config.count` obstacles with `seed + config.seed_offset` and decides their first
  /// velocity at t = 0 with the robots at `robot_positions` (at rest). Throws core::ConfigError
  /// for an invalid config.
  ObstacleSwarm(const DynamicObstaclesConfig& config, std::uint64_t seed, const Points& robot_positions);

  /// Moves every obstacle to `t` (>= time()) at its decided velocity; at every decision instant
  /// crossed the obstacle re-decides with the robots at the given positions and velocities
  /// (the robots' state at `t`, so decisions lag by at most one advance).
  void advanceTo(double t, const Points& robot_positions, const Points& robot_velocities);
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] const std::vector<ObstacleState>& states() const { return states_; }
  /// Largest executed speed [m/s] (a bound until the next decision: <= config max_speed).
  [[nodiscard]] double maxSpeed() const;
  [[nodiscard]] std::size_t size() const { return states_.size(); }
  /// The behaviour model obstacle i executes (probability 1).
  [[nodiscard]] planning::BehaviorHypothesis behavior(std::size_t i) const;
  /// Checkpoint state: time, the random engine, per obstacle position, velocity and next
  /// decision instant (part of Dynamics::saveState). The behaviour models are not part of it: a
  /// swarm drawn from the same config and seed has them.
  [[nodiscard]] nlohmann::json saveState() const;
  /// Restores saveState's form into a swarm drawn from the same config and seed, whose owner
  /// is at `dynamics_time` [s]. Throws CheckpointError (obstacle count or ids, the time of a
  /// non-empty swarm other than dynamics_time, a malformed field) and leaves the swarm unchanged.
  void restoreState(const nlohmann::json& state, double dynamics_time);

 private:
  struct Agent {
    std::shared_ptr<const planning::MovementModel> movement;
    std::shared_ptr<const planning::InteractionModel> interaction;  ///< null = none
    double next_decision{0.0};
  };
  void decide(std::size_t i, double t, const Points& robot_positions, const Points& robot_velocities);

  DynamicObstaclesConfig config_;
  std::vector<ObstacleState> states_;
  std::vector<Agent> agents_;
  std::mt19937_64 rng_;
  double time_{0.0};
};

}  // namespace mrnav::sim
