#pragma once
/// Shared helpers for the spline unit tests: seeded random curves and Gauss-Legendre quadrature.

#include <cmath>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "splines/bezier.hpp"

namespace mrnav::splines::testing {

/// Seeded source of random control points and durations.
class CurveSampler {
 public:
  explicit CurveSampler(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vector3 point(double lo = -1.0, double hi = 1.0) {
    return Vector3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }
  Vector3 direction() {
    std::normal_distribution<double> normal(0.0, 1.0);
    return Vector3(normal(rng_), normal(rng_), normal(rng_)).normalized();
  }
  Bezier curve(int degree, double duration) {
    Points points;
    for (int i = 0; i <= degree; ++i) {
      points.push_back(point());
    }
    return Bezier(std::move(points), duration);
  }
  VectorX vector(int size) {
    VectorX v(size);
    for (int i = 0; i < size; ++i) {
      v[i] = uniform(-1.0, 1.0);
    }
    return v;
  }

 private:
  std::mt19937 rng_;
};

/// Gauss-Legendre rule with `n` nodes on [a, b]; exact for polynomials of degree <= 2n - 1.
inline std::vector<std::pair<double, double>> gaussLegendre(int n, double a, double b) {
  std::vector<std::pair<double, double>> rule;
  const double pi = std::acos(-1.0);
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(pi * (i - 0.25) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0;
      double p1 = x;
      for (int m = 2; m <= n; ++m) {
        const double p2 = ((2.0 * m - 1.0) * x * p1 - (m - 1.0) * p0) / m;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) {
        break;
      }
    }
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    rule.emplace_back(0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * weight);
  }
  return rule;
}

inline double integrate(const std::function<double(double)>& f, double a, double b,
                        int nodes = 40) {
  double sum = 0.0;
  for (const auto& [x, w] : gaussLegendre(nodes, a, b)) {
    sum += w * f(x);
  }
  return sum;
}

/// Direct Bernstein-sum evaluation, the definition of Sec. 3.3 (reference for de Casteljau).
inline Vector3 bernsteinSum(const Bezier& curve, double t) {
  const int h = curve.degree();
  const double u = t / curve.duration();
  Vector3 sum = Vector3::Zero();
  double binomial = 1.0;
  for (int i = 0; i <= h; ++i) {
    sum += curve.controlPoints()[static_cast<std::size_t>(i)] * binomial * std::pow(u, i) *
           std::pow(1.0 - u, h - i);
    binomial = binomial * (h - i) / (i + 1);
  }
  return sum;
}

}  // namespace mrnav::splines::testing
