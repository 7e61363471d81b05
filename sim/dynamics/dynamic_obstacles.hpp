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

#include "core/config.hpp"
#include "dynamics/dynamics.hpp"
#include "planning/planner.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::sim {

/// `stack.world.dynamic_obstacles`: how the obstacles are drawn (Sec. 6.4.1.4 randomisation).
struct DynamicObstaclesConfig {
  int count{0};                                  ///< number of obstacles, >= 0
  Vector3 size_min{Vector3::Constant(1.0)};      ///< smallest box edge per axis [m], > 0 (Sec. 6.4.1.4: 1 m)
  Vector3 size_max{Vector3::Constant(4.0)};      ///< largest box edge per axis [m], >= size_min (4 m)
  /// Initial positions are drawn uniformly in this box (Sec. 6.4.1.4: A = [-12,-12,-2]..[12,12,6]).
  scenario::BoxSpec spawn{Vector3(-12, -12, -2), Vector3(12, 12, 6)};
  /// Goals of goal attractive obstacles are drawn uniformly in this box (Sec. 6.4.1.4: A).
  scenario::BoxSpec goals{Vector3(-12, -12, -2), Vector3(12, 12, 6)};
  /// Rotation centres of rotating obstacles (Sec. 6.4.1.4: [-0.5,-0.5,0]..[0.5,0.5,6]).
  scenario::BoxSpec rotation_centers{Vector3(-0.5, -0.5, 0), Vector3(0.5, 0.5, 6)};
  /// Movement models drawn uniformly per obstacle: goal_attractive, constant_velocity, rotating.
  std::vector<std::string> movements{"goal_attractive", "constant_velocity", "rotating"};
  double desired_speed{0.5};       ///< s^ of every movement model [m/s], >= 0
  double repulsion_strength{0.5};  ///< f^ of the repulsive interaction [m^3/s], >= 0 (0 = none)
  double decision_period_min{0.1};  ///< [s], > 0 (Sec. 6.4.1.4: 0.1 s)
  double decision_period_max{0.5};  ///< [s], >= decision_period_min (0.5 s)
  /// Cap on the executed speed [m/s], > 0: the 1/d^2 repulsion is unbounded near a robot.
  double max_speed{5.0};
  int seed_offset{7919};  ///< obstacles are drawn with the run seed plus this offset

  template <class V>
  void visitFields(V& v) {
    v("count", count, "number of dynamic obstacles, >= 0");
    v("size_min", size_min, "smallest box edge per axis [m], > 0");
    v("size_max", size_max, "largest box edge per axis [m], >= size_min");
    v("spawn", spawn, "box initial positions are drawn in [m]");
    v("goals", goals, "box goals of goal attractive obstacles are drawn in [m]");
    v("rotation_centers", rotation_centers, "box rotation centres are drawn in [m]");
    v("movements", movements, "movement models drawn from: goal_attractive, constant_velocity, rotating");
    v("desired_speed", desired_speed, "desired speed of the movement models [m/s], >= 0");
    v("repulsion_strength", repulsion_strength, "repulsive interaction strength [m^3/s], >= 0");
    v("decision_period_min", decision_period_min, "shortest decision period [s], > 0");
    v("decision_period_max", decision_period_max, "longest decision period [s], >= decision_period_min");
    v("max_speed", max_speed, "cap on the executed speed [m/s], > 0");
    v("seed_offset", seed_offset, "added to the run seed for the obstacle draw");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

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
