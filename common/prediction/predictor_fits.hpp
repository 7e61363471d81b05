#pragma once
/// The three behaviour predictors of Sec. 6.4.1.2 as free functions over one obstacle's history,
/// used by BehaviorPredictor and exposed for tests and benchmarks. docs/prediction.md states how
/// each problem is solved.

#include <Eigen/Core>
#include <cstddef>
#include <iterator>
#include <vector>

#include "core/types.hpp"
#include "prediction/behavior_predictor.hpp"

namespace mrnav::prediction {

/// One obstacle's synchronous history as columns (k = 0..K-1), with the repulsion features
/// u_k = (p^dyn_k - p^robot_k) / |p^dyn_k - p^robot_k|^3 of the repulsive interaction model
/// (zero where the two coincide, as RepulsiveInteraction treats that case).
struct FitInput {
  Eigen::Matrix3Xd obstacle_positions;  ///< p^dyn_hist [m]
  Eigen::Matrix3Xd obstacle_velocities; ///< v^dyn_hist [m/s]
  Eigen::Matrix3Xd robot_positions;     ///< p^robot_hist [m]
  Eigen::Matrix3Xd robot_velocities;    ///< v^robot_hist [m/s]
  Eigen::Matrix3Xd repulsion;           ///< u_k [1/m^2]

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(obstacle_positions.cols()); }
};

/// The repulsion feature (p - p_robot) / |p - p_robot|^3 [1/m^2]; zero below 1e-9 m.
[[nodiscard]] Vector3 repulsionFeature(const Vector3& obstacle_position, const Vector3& robot_position);

/// Lays out `observations` (any sized range of Observation, oldest first) for the fits.
template <class Range>
[[nodiscard]] FitInput makeFitInput(const Range& observations);

/// Goal attractive repulsive predictor (Sec. 6.4.1.2): goal g^ minimising the mean squared
/// distance to the rays p_k + t v_k, t >= 0, within the goal box, then s^ in
/// [0, max_desired_speed] and f^ in [min_repulsion_strength,
/// max_repulsion_strength] minimising the mean squared
/// velocity error.
struct GoalAttractiveFit {
  Vector3 goal{Vector3::Zero()};  ///< g^ [m]
  double speed{0.0};              ///< s^ [m/s]
  double repulsion{0.0};          ///< f^ [m^3/s]
};
/// Requires input.size() >= 1.
[[nodiscard]] GoalAttractiveFit fitGoalAttractiveRepulsive(const FitInput& input, const PredictorConfig& config);

/// Constant velocity repulsive predictor (Sec. 6.4.1.2): v^ free and f^ in
/// [0, max_repulsion_strength] minimising the mean squared velocity error.
struct ConstantVelocityFit {
  Vector3 velocity{Vector3::Zero()};  ///< v^ [m/s]
  double repulsion{0.0};              ///< f^ [m^3/s]
};
/// Requires input.size() >= 1.
[[nodiscard]] ConstantVelocityFit fitConstantVelocityRepulsive(const FitInput& input, const PredictorConfig& config);

/// Rotating repulsive predictor (Sec. 6.4.1.2): rotation centre c^ minimising the mean absolute
/// value of v_k . (p_k - c^) within the rotation centre box (horizontal components, the model's
/// plane of rotation; c^_z is the mean obstacle height clamped to the box), then s^ and f^ as for
/// the goal attractive predictor with r_k = z x (p_k - c^).
struct RotatingFit {
  Vector3 center{Vector3::Zero()};  ///< c^ [m]
  double speed{0.0};                ///< s^ [m/s]
  double repulsion{0.0};            ///< f^ [m^3/s]
};
/// Requires input.size() >= 1.
[[nodiscard]] RotatingFit fitRotatingRepulsive(const FitInput& input, const PredictorConfig& config);

/// Average velocity error E_j = 1/K sum_k |v_k - I(p_k, M(p_k), p^robot_k, v^robot_k)| of one
/// hypothesis over the history [m/s] (Sec. 6.4.1.2, "Assigning probabilities").
[[nodiscard]] double averageVelocityError(const planning::BehaviorHypothesis& hypothesis, const FitInput& input);

/// Softmax of `errors` with base b in (0, 1): p_j = b^E_j / sum_k b^E_k (Sec. 6.4.1.2). Computed
/// relative to the smallest error, so large errors underflow to 0 instead of giving 0 / 0.
[[nodiscard]] std::vector<double> softmaxProbabilities(const std::vector<double>& errors, double base);

/// Minimiser (x, y) of |r - x a - y b|^2 over the box [x_lo, x_hi] x [y_lo, y_hi], given the
/// Gram entries aa = a.a, ab = a.b, bb = b.b, ar = a.r, br = b.r (exact: interior stationary
/// point or the best of the four clamped edge solutions). A zero column takes its lower bound.
struct BoxedLeastSquares2 {
  double x{0.0};
  double y{0.0};
};
[[nodiscard]] BoxedLeastSquares2 solveBoxedLeastSquares2(double aa, double ab, double bb, double ar, double br,
                                                         double x_lo, double x_hi, double y_lo, double y_hi);

template <class Range>
FitInput makeFitInput(const Range& observations) {
  const auto n = static_cast<Eigen::Index>(std::size(observations));
  FitInput in;
  in.obstacle_positions.resize(3, n);
  in.obstacle_velocities.resize(3, n);
  in.robot_positions.resize(3, n);
  in.robot_velocities.resize(3, n);
  in.repulsion.resize(3, n);
  Eigen::Index k = 0;
  for (const Observation& o : observations) {
    in.obstacle_positions.col(k) = o.obstacle_position;
    in.obstacle_velocities.col(k) = o.obstacle_velocity;
    in.robot_positions.col(k) = o.robot_position;
    in.robot_velocities.col(k) = o.robot_velocity;
    in.repulsion.col(k) = repulsionFeature(o.obstacle_position, o.robot_position);
    ++k;
  }
  return in;
}

}  // namespace mrnav::prediction
