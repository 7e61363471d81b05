#pragma once
/// The Ch. 6 world of one lab run (internal to the lab, docs/lab.md "Dynamic obstacles and
/// sensing"): the dynamic obstacles (sim/dynamics sim::ObstacleSwarm) stepped with the robots, every
/// robot's noisy sensing of them and its behaviour predictor (Sec. 6.4.1.1-6.4.1.2), and the
/// imperfect static map the planners get (Sec. 6.4.1.1).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "dynamics/dynamic_obstacles.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"
#include "planning/registry.hpp"
#include "prediction/behavior_predictor.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::lab::detail {

/// The predictor parameters of the scenario's `sensing.predictor` section.
[[nodiscard]] prediction::PredictorConfig predictorConfig(const scenario::Scenario& scenario);

/// `real` after the operations of `sensing.static_map` in order (leaks stay inside `limits`),
/// drawn from `rng`. Sec. 6.4.1.1 / Table 6.13.
[[nodiscard]] map::ObstacleMap imperfectMap(const map::ObstacleMap& real,
                                            const std::vector<scenario::MapOperation>& operations,
                                            const geometry::AlignedBox& limits, std::mt19937_64& rng);

/// Adds the zero-mean Gaussian of covariance diag(`covariance`) (6 values: position, then
/// velocity) to a true obstacle state (Sec. 6.4.1.1, Sigma_i).
void addStateNoise(const std::vector<double>& covariance, std::mt19937_64& rng, Vector3& position,
                   Vector3& velocity);

/// The dynamic obstacles of a run and how each robot senses them.
class ObstacleWorld {
 public:
  /// Draws the obstacles of `world.seed` (the robots at their starts) and the planners' static
  /// map. `input` says what the planners read (no predictions are fitted unless kPredicted).
  ObstacleWorld(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                planning::DynamicObstacleInput input,
                const prediction::PredictorConfig& predictor = prediction::PredictorConfig());

  /// Whether the run has dynamic obstacles.
  [[nodiscard]] bool active() const { return swarm_.size() > 0; }
  /// The static map planners get: the imperfect copy, or the real map.
  [[nodiscard]] const map::ObstacleMap* plannerMap() const { return planner_map_; }
  /// Whether the planners' map differs from the real one.
  [[nodiscard]] bool imperfectStaticMap() const { return imperfect_ != nullptr; }

  /// Moves the obstacles to `t` (>= the last call) with the robots' states at t, and feeds the
  /// behaviour predictors at every sensing instant k / rate reached (with the state at t).
  void advanceTo(double t, const Points& robot_positions, const Points& robot_velocities);
  /// The true regions the obstacles occupy at the last advance (world frame).
  [[nodiscard]] const std::vector<geometry::AlignedBox>& trueBoxes() const { return boxes_; }
  /// Bound on every obstacle's speed [m/s] (the swarm's max_speed cap).
  [[nodiscard]] double speedCap() const { return speed_cap_; }
  [[nodiscard]] const sim::ObstacleSwarm& swarm() const { return swarm_; }

  /// What robot `robot` senses at the last advance, into `snapshot`: the obstacles with noisy
  /// states and shapes in Snapshot::dynamic_obstacles (with predictions for kPredicted), or as
  /// Snapshot::robots for kAsRobots.
  void sense(std::size_t robot, planning::Snapshot& snapshot);

  /// Observations fed to the predictors and predictions made (for summary.json).
  [[nodiscard]] std::uint64_t observations() const { return observations_; }
  [[nodiscard]] std::uint64_t rejectedObservations() const { return rejected_; }

 private:
  void observeAll(double t, const Points& robot_positions, const Points& robot_velocities);

  scenario::SensingConfig sensing_;
  planning::DynamicObstacleInput input_;
  double speed_cap_{0.0};
  sim::ObstacleSwarm swarm_;
  std::vector<geometry::AlignedBox> boxes_;
  std::shared_ptr<const map::ObstacleMap> imperfect_;
  const map::ObstacleMap* planner_map_{nullptr};
  /// Per robot and obstacle: the sensed half-extent change per axis (sigma_i).
  std::vector<std::vector<Vector3>> shape_offsets_;
  std::vector<prediction::BehaviorPredictor> predictors_;
  std::mt19937_64 noise_;
  std::uint64_t next_observation_{0};
  std::uint64_t observations_{0};
  std::uint64_t rejected_{0};
};

}  // namespace mrnav::lab::detail
