#include "splines/bezier.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mrnav::splines {
namespace {

// Binomials C(n, k) for n < kBinomialRows, built once by Pascal's rule (exact up to n = 56 in
// double, relative error ~1e-16 beyond). Energy Hessians need rows up to 2 * degree.
constexpr int kBinomialRows = 129;

class BinomialTable {
 public:
  BinomialTable() : rows_(kBinomialRows) {
    for (int n = 0; n < kBinomialRows; ++n) {
      auto& row = rows_[static_cast<std::size_t>(n)];
      row.assign(static_cast<std::size_t>(n) + 1, 1.0);
      for (int k = 1; k < n; ++k) {
        const auto& prev = rows_[static_cast<std::size_t>(n) - 1];
        row[static_cast<std::size_t>(k)] =
            prev[static_cast<std::size_t>(k) - 1] + prev[static_cast<std::size_t>(k)];
      }
    }
  }
  [[nodiscard]] double operator()(int n, int k) const {
    if (k < 0 || k > n) {
      return 0.0;
    }
    if (n < kBinomialRows) {
      return rows_[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
    }
    k = std::min(k, n - k);
    double value = 1.0;
    for (int j = 1; j <= k; ++j) {
      value = value * static_cast<double>(n - k + j) / static_cast<double>(j);
    }
    return value;
  }

 private:
  std::vector<std::vector<double>> rows_;
};

const BinomialTable& binomialTable() {
  static const BinomialTable table;
  return table;
}

void checkDegree(int degree, const char* who) {
  if (degree < 0) {
    throw std::invalid_argument(std::string(who) + ": degree must be >= 0, got " +
                                std::to_string(degree));
  }
}

void checkOrder(int k, const char* who) {
  if (k < 0) {
    throw std::invalid_argument(std::string(who) + ": derivative order must be >= 0, got " +
                                std::to_string(k));
  }
}

void checkDuration(double duration, const char* who) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument(std::string(who) + ": duration must be finite and > 0, got " +
                                std::to_string(duration));
  }
}

double clampTime(double t, double duration) {
  if (std::isnan(t)) {
    throw std::invalid_argument("Bezier: evaluation time is NaN");
  }
  return std::clamp(t, 0.0, duration);
}

// Scratch space for de Casteljau: on the stack up to kStackPoints control points.
constexpr std::size_t kStackPoints = 32;

template <typename Fn>
auto withScratch(std::size_t count, Fn&& fn) {
  if (count <= kStackPoints) {
    std::array<Vector3, kStackPoints> buffer;
    return fn(buffer.data());
  }
  Points buffer(count);
  return fn(buffer.data());
}

// In-place de Casteljau on points[0..n]; returns the point at u in [0, 1].
Vector3 deCasteljau(Vector3* points, int n, double u) {
  const double v = 1.0 - u;
  for (int level = n; level > 0; --level) {
    for (int i = 0; i < level; ++i) {
      points[i] = v * points[i] + u * points[i + 1];
    }
  }
  return points[0];
}

// In-place k-th forward differences of points[0..h], scaled to time derivatives.
void differentiate(Vector3* points, int h, int k, double duration) {
  for (int level = 0; level < k; ++level) {
    for (int i = 0; i < h - level; ++i) {
      points[i] = points[i + 1] - points[i];
    }
  }
  const double scale = fallingFactorial(h, k) / std::pow(duration, k);
  for (int i = 0; i <= h - k; ++i) {
    points[i] *= scale;
  }
}

// Unscaled maps cached per (degree, k): Delta^k with the falling factorial, and its energy
// Hessian for T = 1. Scaling by the duration is a single multiplication.
struct UnitMaps {
  MatrixX derivative;
  MatrixX energy;
};

MatrixX unitDerivativeMatrix(int h, int k) {
  const int n = h - k;
  MatrixX d = MatrixX::Zero(n + 1, h + 1);
  const double scale = fallingFactorial(h, k);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= k; ++j) {
      const double sign = ((k - j) % 2 == 0) ? 1.0 : -1.0;
      d(i, i + j) = scale * sign * binomialTable()(k, j);
    }
  }
  return d;
}

// Gram matrix of the degree-n Bernstein basis on [0, 1]:
// integral B_i B_j = C(n,i) C(n,j) / ((2n + 1) C(2n, i + j)).
MatrixX bernsteinGram(int n) {
  MatrixX m(n + 1, n + 1);
  for (int i = 0; i <= n; ++i) {
    for (int j = i; j <= n; ++j) {
      const double value = binomialTable()(n, i) * binomialTable()(n, j) /
                           (static_cast<double>(2 * n + 1) * binomialTable()(2 * n, i + j));
      m(i, j) = value;
      m(j, i) = value;
    }
  }
  return m;
}

UnitMaps computeUnitMaps(int h, int k) {
  UnitMaps maps;
  maps.derivative = unitDerivativeMatrix(h, k);
  const MatrixX gram = bernsteinGram(h - k);
  MatrixX q = maps.derivative.transpose() * gram * maps.derivative;
  maps.energy = 0.5 * (q + q.transpose());
  return maps;
}

// Thread-local so hot QP-building loops never contend on a lock.
const UnitMaps& unitMaps(int h, int k) {
  constexpr int kCachedDegrees = 64;
  if (h >= kCachedDegrees) {
    thread_local UnitMaps uncached;
    uncached = computeUnitMaps(h, k);
    return uncached;
  }
  thread_local std::vector<std::vector<std::unique_ptr<UnitMaps>>> cache(kCachedDegrees);
  auto& row = cache[static_cast<std::size_t>(h)];
  if (row.empty()) {
    row.resize(static_cast<std::size_t>(h) + 1);
  }
  auto& slot = row[static_cast<std::size_t>(k)];
  if (!slot) {
    slot = std::make_unique<UnitMaps>(computeUnitMaps(h, k));
  }
  return *slot;
}

}  // namespace

double binomial(int n, int k) { return binomialTable()(n, k); }

double fallingFactorial(int h, int k) {
  double value = 1.0;
  for (int j = 0; j < k; ++j) {
    value *= static_cast<double>(h - j);
  }
  return value;
}

Bezier::Bezier(Points control_points, double duration)
    : control_points_(std::move(control_points)), duration_(duration) {
  if (control_points_.empty()) {
    throw std::invalid_argument("Bezier: needs at least one control point");
  }
  checkDuration(duration_, "Bezier");
  for (std::size_t i = 0; i < control_points_.size(); ++i) {
    if (!control_points_[i].allFinite()) {
      throw std::invalid_argument("Bezier: control point " + std::to_string(i) + " is not finite");
    }
  }
}

Vector3 Bezier::eval(double t) const {
  const double u = clampTime(t, duration_) / duration_;
  const int h = degree();
  return withScratch(control_points_.size(), [&](Vector3* scratch) {
    std::copy(control_points_.begin(), control_points_.end(), scratch);
    return deCasteljau(scratch, h, u);
  });
}

Vector3 Bezier::derivative(double t, int k) const {
  checkOrder(k, "Bezier::derivative");
  const int h = degree();
  if (k > h) {
    return Vector3::Zero();
  }
  const double u = clampTime(t, duration_) / duration_;
  return withScratch(control_points_.size(), [&](Vector3* scratch) {
    std::copy(control_points_.begin(), control_points_.end(), scratch);
    differentiate(scratch, h, k, duration_);
    return deCasteljau(scratch, h - k, u);
  });
}

Bezier Bezier::derivativeCurve(int k) const {
  checkOrder(k, "Bezier::derivativeCurve");
  const int h = degree();
  if (k > h) {
    return Bezier(Points{Vector3::Zero()}, duration_);
  }
  Points points = control_points_;
  differentiate(points.data(), h, k, duration_);
  points.resize(static_cast<std::size_t>(h - k) + 1);
  return Bezier(std::move(points), duration_);
}

double Bezier::maxDerivativeNormBound(int k) const {
  checkOrder(k, "Bezier::maxDerivativeNormBound");
  const int h = degree();
  if (k > h) {
    return 0.0;
  }
  return withScratch(control_points_.size(), [&](Vector3* scratch) {
    std::copy(control_points_.begin(), control_points_.end(), scratch);
    differentiate(scratch, h, k, duration_);
    double best = 0.0;
    for (int i = 0; i <= h - k; ++i) {
      best = std::max(best, scratch[i].norm());
    }
    return best;
  });
}

double Bezier::maxDerivativeNormSampled(int k, int samples) const {
  checkOrder(k, "Bezier::maxDerivativeNormSampled");
  if (samples < 2) {
    throw std::invalid_argument("Bezier::maxDerivativeNormSampled: needs >= 2 samples, got " +
                                std::to_string(samples));
  }
  const int h = degree();
  if (k > h) {
    return 0.0;
  }
  return withScratch(2 * control_points_.size(), [&](Vector3* scratch) {
    Vector3* derived = scratch;
    Vector3* work = scratch + control_points_.size();
    std::copy(control_points_.begin(), control_points_.end(), derived);
    differentiate(derived, h, k, duration_);
    double best = 0.0;
    for (int s = 0; s < samples; ++s) {
      const double u = static_cast<double>(s) / static_cast<double>(samples - 1);
      std::copy(derived, derived + (h - k + 1), work);
      best = std::max(best, deCasteljau(work, h - k, u).norm());
    }
    return best;
  });
}

Bezier Bezier::timeScaled(double factor) const {
  checkDuration(factor, "Bezier::timeScaled (factor)");
  return Bezier(control_points_, duration_ * factor);
}

Bezier Bezier::elevated(int new_degree) const {
  const int h = degree();
  if (new_degree < h) {
    throw std::invalid_argument("Bezier::elevated: new degree " + std::to_string(new_degree) +
                                " is below the current degree " + std::to_string(h));
  }
  Points points = control_points_;
  points.reserve(static_cast<std::size_t>(new_degree) + 1);
  for (int m = h; m < new_degree; ++m) {
    // Degree m -> m + 1: Q_i = i/(m+1) P_{i-1} + (1 - i/(m+1)) P_i, updated from the back.
    points.push_back(points.back());
    for (int i = m; i >= 1; --i) {
      const double w = static_cast<double>(i) / static_cast<double>(m + 1);
      points[static_cast<std::size_t>(i)] = w * points[static_cast<std::size_t>(i) - 1] +
                                            (1.0 - w) * points[static_cast<std::size_t>(i)];
    }
  }
  return Bezier(std::move(points), duration_);
}

std::pair<Bezier, Bezier> Bezier::split(double t) const {
  if (!(t > 0.0 && t < duration_)) {
    throw std::invalid_argument("Bezier::split: time must be in (0, " + std::to_string(duration_) +
                                "), got " + std::to_string(t));
  }
  const double u = t / duration_;
  const double v = 1.0 - u;
  const std::size_t count = control_points_.size();
  Points work = control_points_;
  Points left(count);
  Points right(count);
  left[0] = work[0];
  right[count - 1] = work[count - 1];
  for (std::size_t level = 1; level < count; ++level) {
    for (std::size_t i = 0; i + level < count; ++i) {
      work[i] = v * work[i] + u * work[i + 1];
    }
    left[level] = work[0];
    right[count - 1 - level] = work[count - 1 - level];
  }
  return {Bezier(std::move(left), t), Bezier(std::move(right), duration_ - t)};
}

double Bezier::energy(int k) const {
  checkOrder(k, "Bezier::energy");
  const int h = degree();
  if (k > h) {
    return 0.0;
  }
  const int n = h - k;
  return withScratch(control_points_.size(), [&](Vector3* scratch) {
    std::copy(control_points_.begin(), control_points_.end(), scratch);
    differentiate(scratch, h, k, duration_);
    const auto& c = binomialTable();
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        sum += scratch[i].dot(scratch[j]) * c(n, i) * c(n, j) / c(2 * n, i + j);
      }
    }
    return sum * duration_ / static_cast<double>(2 * n + 1);
  });
}

namespace linear_maps {

MatrixX derivativeControlPoints(int degree, int k, double duration) {
  checkDegree(degree, "linear_maps::derivativeControlPoints");
  checkOrder(k, "linear_maps::derivativeControlPoints");
  checkDuration(duration, "linear_maps::derivativeControlPoints");
  if (k > degree) {
    return MatrixX::Zero(1, degree + 1);
  }
  return unitMaps(degree, k).derivative / std::pow(duration, k);
}

Eigen::RowVectorXd evaluation(int degree, int k, double t, double duration) {
  checkDegree(degree, "linear_maps::evaluation");
  checkOrder(k, "linear_maps::evaluation");
  checkDuration(duration, "linear_maps::evaluation");
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(degree + 1);
  if (k > degree) {
    return row;
  }
  const int n = degree - k;
  const double u = clampTime(t, duration) / duration;
  const double v = 1.0 - u;
  // Bernstein basis of degree n at u by the de Casteljau recurrence (stable), built in the
  // tail of `row` so no scratch allocation is needed: b_j ends in row[k + j].
  row[k + 0] = 1.0;
  for (int m = 1; m <= n; ++m) {
    // Extend degree m - 1 -> m in place, stored at row[k .. k + m].
    row[k + m] = u * row[k + m - 1];
    for (int j = m - 1; j >= 1; --j) {
      row[k + j] = v * row[k + j] + u * row[k + j - 1];
    }
    row[k + 0] = v * row[k + 0];
  }
  // r_c = scale * sum_i b_i (-1)^(k - (c - i)) C(k, c - i); process columns low to high so the
  // basis values (stored at offset k, read at indices >= c) are consumed before overwriting.
  const double scale = fallingFactorial(degree, k) / std::pow(duration, k);
  const auto& c = binomialTable();
  for (int col = 0; col <= degree; ++col) {
    double sum = 0.0;
    const int i_lo = std::max(0, col - k);
    const int i_hi = std::min(n, col);
    for (int i = i_lo; i <= i_hi; ++i) {
      const int j = col - i;
      const double sign = ((k - j) % 2 == 0) ? 1.0 : -1.0;
      sum += row[k + i] * sign * c(k, j);
    }
    row[col] = scale * sum;
  }
  return row;
}

MatrixX energyHessian(int degree, int k, double duration) {
  checkDegree(degree, "linear_maps::energyHessian");
  checkOrder(k, "linear_maps::energyHessian");
  checkDuration(duration, "linear_maps::energyHessian");
  if (k > degree) {
    return MatrixX::Zero(degree + 1, degree + 1);
  }
  // Q = T * D_T' M D_T with D_T = D_1 / T^k, i.e. Q_1 / T^(2k - 1).
  return unitMaps(degree, k).energy / std::pow(duration, 2 * k - 1);
}

MatrixX elevation(int degree) {
  checkDegree(degree, "linear_maps::elevation");
  MatrixX e = MatrixX::Zero(degree + 2, degree + 1);
  const double denominator = static_cast<double>(degree + 1);
  for (int i = 0; i <= degree + 1; ++i) {
    const double w = static_cast<double>(i) / denominator;
    if (i >= 1) {
      e(i, i - 1) = w;
    }
    if (i <= degree) {
      e(i, i) = 1.0 - w;
    }
  }
  return e;
}

}  // namespace linear_maps

}  // namespace mrnav::splines
