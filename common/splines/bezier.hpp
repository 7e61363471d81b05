#pragma once
/// Bezier curves of any degree (Sec. 3.3) and the linear maps QP builders use
/// (conventions: "Bezier curves expose the linear maps from control points ...").

#include "core/types.hpp"

namespace mrnav::splines {

/// f(t) = sum_i P_i C(h,i) (t/T)^i (1 - t/T)^(h-i), t in [0, T] (Sec. 3.3, the convex hull
/// property of Sec. 3.3.1 holds). Invariants: >= 1 control point, T > 0, all finite
/// (throws std::invalid_argument).
class Bezier {
 public:
  Bezier() = default;
  Bezier(Points control_points, double duration);

  [[nodiscard]] int degree() const { return static_cast<int>(control_points_.size()) - 1; }
  [[nodiscard]] double duration() const { return duration_; }
  [[nodiscard]] const Points& controlPoints() const { return control_points_; }

  /// Position at t (clamped to [0, T]); de Casteljau, stable for high degrees.
  [[nodiscard]] Vector3 eval(double t) const;
  /// k-th time derivative at t (clamped to [0, T]); zero when k > degree.
  [[nodiscard]] Vector3 derivative(double t, int k) const;
  /// The k-th derivative as a Bezier of degree h - k (a single zero point when k > h).
  [[nodiscard]] Bezier derivativeCurve(int k) const;
  /// Upper bound of |f^(k)(t)| over [0, T]: max norm of the derivative's control points
  /// (convex hull property); this is what the planners' dynamic-limit checks use.
  [[nodiscard]] double maxDerivativeNormBound(int k) const;
  /// max |f^(k)(t)| over `samples` uniform samples (inclusive of both ends), >= 2 samples.
  [[nodiscard]] double maxDerivativeNormSampled(int k, int samples) const;
  /// Same control points, duration multiplied by `factor` > 0; derivatives scale by 1/factor^k.
  [[nodiscard]] Bezier timeScaled(double factor) const;
  /// Equivalent curve of degree `new_degree` >= degree() (order elevation).
  [[nodiscard]] Bezier elevated(int new_degree) const;
  /// The two halves at t in (0, T).
  [[nodiscard]] std::pair<Bezier, Bezier> split(double t) const;
  /// Integral over [0, T] of |f^(k)(t)|^2.
  [[nodiscard]] double energy(int k) const;

 private:
  Points control_points_{Vector3::Zero()};
  double duration_{1.0};
};

/// Binomial coefficient C(n, k) (0 unless 0 <= k <= n; exact for n <= 56).
[[nodiscard]] double binomial(int n, int k);
/// Falling factorial h! / (h - k)!, the scale of the k-th derivative's control points.
[[nodiscard]] double fallingFactorial(int h, int k);

/// Linear maps on one axis: a degree-h curve of duration T is the vector p (h+1) of one
/// coordinate of its control points; every map below applies per axis.
namespace linear_maps {

/// (h-k+1) x (h+1) matrix D with D p = control points of the k-th derivative (for k > h: 1 x (h+1) zero).
[[nodiscard]] MatrixX derivativeControlPoints(int degree, int k, double duration);
/// 1 x (h+1) row r with r p = f^(k)(t); t in [0, T].
[[nodiscard]] Eigen::RowVectorXd evaluation(int degree, int k, double t, double duration);
/// (h+1) x (h+1) symmetric PSD Q with p' Q p = integral_0^T (f^(k))^2 dt.
[[nodiscard]] MatrixX energyHessian(int degree, int k, double duration);
/// (h+2) x (h+1) order elevation matrix E with E p = control points of the degree h+1 curve.
[[nodiscard]] MatrixX elevation(int degree);

}  // namespace linear_maps

}  // namespace mrnav::splines
