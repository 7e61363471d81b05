#pragma once
/// Piecewise Bezier trajectories: the output of every planner (Alg. 3, Sec. 6.3.3).

#include "splines/bezier.hpp"

#include <vector>

namespace mrnav::splines {

/// Sequence of Bezier pieces played back to back from t = 0; pieces may have different degrees.
/// Evaluation outside [0, duration()] clamps (holds the end state of position, derivatives of the
/// clamped time). Continuity between pieces is not enforced by the type; `continuityError()`
/// measures it.
class PiecewiseBezier {
 public:
  PiecewiseBezier() = default;
  explicit PiecewiseBezier(std::vector<Bezier> pieces);

  [[nodiscard]] bool empty() const { return pieces_.empty(); }
  [[nodiscard]] std::size_t size() const { return pieces_.size(); }
  [[nodiscard]] const std::vector<Bezier>& pieces() const { return pieces_; }
  [[nodiscard]] const Bezier& piece(std::size_t i) const { return pieces_.at(i); }
  [[nodiscard]] double duration() const { return duration_; }

  /// Index of the piece active at t and the local time within it (t clamped to [0, duration]).
  [[nodiscard]] std::pair<std::size_t, double> locate(double t) const;
  [[nodiscard]] Vector3 eval(double t) const;
  [[nodiscard]] Vector3 derivative(double t, int k) const;
  /// Upper bound of |f^(k)| over the whole trajectory (max over pieces' control-point bounds).
  [[nodiscard]] double maxDerivativeNormBound(int k) const;
  /// Largest jump |f_i^(k)(T_i) - f_{i+1}^(k)(0)| over piece boundaries for k in [0, degree].
  [[nodiscard]] double continuityError(int degree) const;

  void append(const Bezier& piece);
  /// This trajectory followed by `next` (not re-timed, not made continuous).
  [[nodiscard]] PiecewiseBezier concatenated(const PiecewiseBezier& next) const;
  /// Every piece's duration multiplied by factor > 0 (temporal rescaling, Sec. 4.5.4).
  [[nodiscard]] PiecewiseBezier timeScaled(double factor) const;
  /// The part of the trajectory on [t, duration()] re-based to start at 0 (empty if t >= duration).
  [[nodiscard]] PiecewiseBezier tail(double t) const;

 private:
  std::vector<Bezier> pieces_;
  std::vector<double> start_times_;
  double duration_{0.0};
};

}  // namespace mrnav::splines
