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

/// Parameters of the predictors (Sec. 6.4.1.2 and 6.4.1.4). Where the text gives no value the
/// default is this project's choice (docs/prediction.md "Parameters").
struct PredictorConfig {
  /// History length K: observations kept per obstacle (older ones are dropped), in [2, 10000].
  /// The text does not state K; 20 observations span 2 s at a 10 Hz sensing rate.
  int history_length{20};
  /// Softmax base b of the probabilities p_j = b^E_j / sum_k b^E_k, in (0, 1) (the text gives
  /// no value).
  double softmax_base{0.1};
  /// Lower corner of the box the goal estimate g^ is bounded to [m, world frame]; default the
  /// box A goals are sampled in (Sec. 6.4.1.4).
  Vector3 goal_box_min{-12.0, -12.0, -2.0};
  /// Upper corner of the goal box [m, world frame], >= goal_box_min per axis (Sec. 6.4.1.4).
  Vector3 goal_box_max{12.0, 12.0, 6.0};
  /// Lower corner of the box the rotation centre estimate c^ is bounded to [m, world frame]. The
  /// text's LP is unbounded for straight-line histories; the bound makes it well posed. Default
  /// box A (Sec. 6.4.1.4).
  Vector3 rotation_center_box_min{-12.0, -12.0, -2.0};
  /// Upper corner of the rotation centre box [m, world frame], >= the lower corner per axis.
  Vector3 rotation_center_box_max{12.0, 12.0, 6.0};
  /// Upper bound of the desired speed estimates s^ [m/s], in (0, 1000]; estimates are in
  /// [0, max_desired_speed] (the text's largest obstacle speed is 5 m/s, Table 6.5).
  double max_desired_speed{10.0};
  /// Upper bound of the repulsion strength estimates f^ [m^3/s], in [0, 1e6]; estimates are in
  /// [min_repulsion_strength, max_repulsion_strength] (the text's largest strength is 6, Table 6.4).
  double max_repulsion_strength{10.0};
  /// Lower bound of the repulsion strength estimates f^ [m^3/s], in [-1e6, max_repulsion_strength].
  /// The default 0 models repelled obstacles only; a negative bound lets the fits model
  /// obstacles attracted to the robot (Table 6.4 exp. 19 flies among obstacles with f^ = -0.5,
  /// and its scenario sets -max_repulsion_strength).
  double min_repulsion_strength{0.0};
  /// Smoothing a of the L1 rotation centre fit [m^2/s], in (0, 1e3]: |r| is replaced by the
  /// pseudo-Huber a (sqrt(a^2 + r^2) - a), which is |r| within a (docs/prediction.md).
  double rotation_fit_smoothing{1e-3};
  /// Iteration limit of each Ceres fit (goal, rotation centre), in [1, 1000].
  int fit_max_iterations{50};
  /// Refinement rounds of the goal attractive and rotating predictors, in [0, 10]: each round
  /// repeats the goal (centre) estimation on the velocities with the fitted repulsion removed,
  /// v_k - f^ u_k, refits s^, f^, and the fit with the smallest velocity error is kept. 0 is the
  /// text's two-step estimation (docs/prediction.md "Refinement").
  int refinement_rounds{0};
  /// Also try, for the goal attractive predictor, the goal where the mean direction of travel
  /// leaves the goal box, and keep whichever goal gives the smaller velocity error. Under
  /// velocity noise the text's ray fit pulls the goal of a straight-moving obstacle onto its path
  /// (docs/prediction.md "Heading candidate"). false is the text's estimator.
  bool heading_goal_candidate{false};

  template <class V>
  void visitFields(V& v) {
    v("history_length", history_length, "observations kept per obstacle (K), in [2, 10000]");
    v("softmax_base", softmax_base, "softmax base b of the behaviour probabilities, in (0, 1)");
    v("goal_box_min", goal_box_min, "lower corner of the goal estimate's box [m] (box A)");
    v("goal_box_max", goal_box_max, "upper corner of the goal estimate's box [m] (box A)");
    v("rotation_center_box_min", rotation_center_box_min,
      "lower corner of the rotation centre estimate's box [m] (box A)");
    v("rotation_center_box_max", rotation_center_box_max,
      "upper corner of the rotation centre estimate's box [m] (box A)");
    v("max_desired_speed", max_desired_speed, "upper bound of desired speed estimates [m/s], in (0, 1000]");
    v("max_repulsion_strength", max_repulsion_strength,
      "upper bound of repulsion strength estimates [m^3/s], in [0, 1e6]");
    v("min_repulsion_strength", min_repulsion_strength,
      "lower bound of repulsion strength estimates [m^3/s], in [-1e6, max_repulsion_strength]; < 0 models attraction");
    v("rotation_fit_smoothing", rotation_fit_smoothing,
      "pseudo-Huber smoothing of the L1 rotation centre fit [m^2/s], in (0, 1000]");
    v("fit_max_iterations", fit_max_iterations, "iteration limit of each Ceres fit, in [1, 1000]");
    v("refinement_rounds", refinement_rounds,
      "goal / centre re-estimations with the fitted repulsion removed, in [0, 10]; 0 = the text's two steps");
    v("heading_goal_candidate", heading_goal_candidate,
      "also try the goal straight ahead (box exit of the mean heading); false = the text's estimator");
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
