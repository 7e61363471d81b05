#pragma once
/// Online behaviour prediction of dynamic obstacles (Sec. 6.4.1.2): for every sensed obstacle a
/// robot keeps the recent position and velocity history of the obstacle and of itself, fits the
/// three predictors (goal attractive repulsive, constant velocity repulsive, rotating repulsive)
/// and turns their average velocity errors into probabilities with a softmax of base b.
///
/// The interface is shared by the batch lab and `services/behavior_predictor`.

#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/config.hpp"
#include "core/types.hpp"
#include "planning/planner.hpp"

namespace mrnav::prediction {

/// One synchronous observation (Sec. 6.4.1.2, p^dyn_hist,k, v^dyn_hist,k, p^robot_hist,k,
/// v^robot_hist,k): the obstacle's sensed state and the predicting robot's own state.
struct Observation {
  double t{0.0};                               ///< time of the observation [s]
  Vector3 obstacle_position{Vector3::Zero()};  ///< [m, world frame]
  Vector3 obstacle_velocity{Vector3::Zero()};  ///< [m/s, world frame]
  Vector3 robot_position{Vector3::Zero()};     ///< [m, world frame]
  Vector3 robot_velocity{Vector3::Zero()};     ///< [m/s, world frame]
};

/// Parameters of the predictors (Sec. 6.4.1.2 and 6.4.1.4). The implementation adds the fields
/// it needs; every field has the dissertation's default where the text gives one.
struct PredictorConfig {
  /// History length K: observations kept per obstacle (older ones are dropped), >= 2.
  int history_length{20};
  /// Softmax base b of the probabilities p_j = b^E_j / sum_k b^E_k, in (0, 1).
  double softmax_base{0.1};

  template <class V>
  void visitFields(V& v) {
    v("history_length", history_length, "observations kept per obstacle (K), >= 2");
    v("softmax_base", softmax_base, "softmax base b of the behaviour probabilities, in (0, 1)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// The behaviour models of one obstacle predicted from its history.
struct Prediction {
  /// One hypothesis per predictor that could be fitted (goal attractive, constant velocity,
  /// rotating, in that order), each with its softmax probability; empty while the history is
  /// shorter than two observations.
  std::vector<planning::BehaviorHypothesis> behaviors;
  /// Average velocity error E_j of each hypothesis [m/s], same order as `behaviors`.
  std::vector<double> errors;
};

/// Keeps the histories of every obstacle one robot senses and predicts their behaviours.
/// Not thread-safe; one instance per predicting robot.
class BehaviorPredictor {
 public:
  /// Throws core::ConfigError for an invalid config.
  explicit BehaviorPredictor(PredictorConfig config = {});

  /// Appends an observation of obstacle `id`. Returns false (and keeps the history unchanged)
  /// for non-finite values or a time not after the obstacle's last observation.
  bool observe(std::uint32_t id, const Observation& observation);
  /// Fits the three predictors to obstacle `id`'s history (empty prediction for an unknown id).
  [[nodiscard]] Prediction predict(std::uint32_t id) const;
  /// Drops obstacle `id`'s history (an obstacle no longer sensed).
  void forget(std::uint32_t id);
  /// Obstacles with a history.
  [[nodiscard]] std::size_t size() const { return histories_.size(); }
  [[nodiscard]] const PredictorConfig& config() const { return config_; }

 private:
  PredictorConfig config_;
  std::unordered_map<std::uint32_t, std::deque<Observation>> histories_;
};

}  // namespace mrnav::prediction
