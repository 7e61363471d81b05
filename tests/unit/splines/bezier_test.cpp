#include "splines/bezier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spline_test_support.hpp"

namespace mrnav::splines {
namespace {

using testing::CurveSampler;

constexpr int kMaxDegree = 15;

double relativeError(const Vector3& actual, const Vector3& expected, double scale) {
  return (actual - expected).norm() / std::max(1.0, scale);
}

TEST(Bezier, DefaultIsConstantZeroOfUnitDuration) {
  const Bezier curve;
  EXPECT_EQ(curve.degree(), 0);
  EXPECT_DOUBLE_EQ(curve.duration(), 1.0);
  EXPECT_EQ(curve.eval(0.5), Vector3::Zero());
}

TEST(Bezier, RejectsEmptyControlPoints) {
  EXPECT_THROW(Bezier(Points{}, 1.0), std::invalid_argument);
}

TEST(Bezier, RejectsNonPositiveOrNonFiniteDuration) {
  const Points points{Vector3::Zero(), Vector3::Ones()};
  EXPECT_THROW(Bezier(points, 0.0), std::invalid_argument);
  EXPECT_THROW(Bezier(points, -1.0), std::invalid_argument);
  EXPECT_THROW(Bezier(points, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(Bezier(points, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(Bezier, RejectsNonFiniteControlPoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Bezier(Points{Vector3::Zero(), Vector3(0, nan, 0)}, 1.0), std::invalid_argument);
}

TEST(Bezier, RejectsNegativeDerivativeOrder) {
  const Bezier curve(Points{Vector3::Zero(), Vector3::Ones()}, 1.0);
  EXPECT_THROW((void)curve.derivative(0.5, -1), std::invalid_argument);
  EXPECT_THROW((void)curve.derivativeCurve(-1), std::invalid_argument);
  EXPECT_THROW((void)curve.maxDerivativeNormBound(-1), std::invalid_argument);
  EXPECT_THROW((void)curve.energy(-1), std::invalid_argument);
}

TEST(Bezier, InterpolatesFirstAndLastControlPoints) {
  CurveSampler sampler(1);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 2.5);
    EXPECT_EQ(curve.eval(0.0), curve.controlPoints().front());
    EXPECT_EQ(curve.eval(2.5), curve.controlPoints().back());
  }
}

TEST(Bezier, EvaluationMatchesBernsteinDefinition) {
  CurveSampler sampler(2);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 1.7);
    for (int s = 0; s <= 20; ++s) {
      const double t = 1.7 * s / 20.0;
      EXPECT_LT((curve.eval(t) - testing::bernsteinSum(curve, t)).norm(), 1e-12)
          << "degree " << h << " t " << t;
    }
  }
}

TEST(Bezier, ClampsTimeOutsideDomain) {
  CurveSampler sampler(3);
  const Bezier curve = sampler.curve(5, 2.0);
  EXPECT_EQ(curve.eval(-1.0), curve.eval(0.0));
  EXPECT_EQ(curve.eval(3.0), curve.eval(2.0));
  EXPECT_EQ(curve.derivative(3.0, 2), curve.derivative(2.0, 2));
  EXPECT_THROW((void)curve.eval(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(Bezier, SamplesLieInConvexHullOfControlPoints) {
  // Sec. 3.3.1: checked with the control-point AABB and the support in random directions.
  CurveSampler sampler(4);
  for (int h = 1; h <= kMaxDegree; ++h) {
    for (int trial = 0; trial < 5; ++trial) {
      const Bezier curve = sampler.curve(h, sampler.uniform(0.5, 3.0));
      Vector3 lo = curve.controlPoints().front();
      Vector3 hi = lo;
      for (const Vector3& p : curve.controlPoints()) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      std::vector<Vector3> directions;
      directions.reserve(30);
      for (int d = 0; d < 30; ++d) {
        directions.push_back(sampler.direction());
      }
      for (int s = 0; s <= 50; ++s) {
        const Vector3 x = curve.eval(curve.duration() * s / 50.0);
        EXPECT_TRUE((x.array() >= lo.array() - 1e-12).all() &&
                    (x.array() <= hi.array() + 1e-12).all());
        for (const Vector3& d : directions) {
          double support = -std::numeric_limits<double>::infinity();
          for (const Vector3& p : curve.controlPoints()) {
            support = std::max(support, d.dot(p));
          }
          EXPECT_LE(d.dot(x), support + 1e-12);
        }
      }
    }
  }
}

TEST(Bezier, DerivativesMatchCentralFiniteDifferences) {
  CurveSampler sampler(5);
  for (int h = 1; h <= kMaxDegree; ++h) {
    const double duration = sampler.uniform(1.0, 3.0);
    const Bezier curve = sampler.curve(h, duration);
    for (int k = 1; k <= std::min(h, 5); ++k) {
      const double step = 1e-5 * duration;
      const double scale = curve.maxDerivativeNormBound(k) + curve.maxDerivativeNormBound(k - 1);
      for (int s = 1; s < 10; ++s) {
        const double t = duration * s / 10.0;
        const Vector3 fd =
            (curve.derivative(t + step, k - 1) - curve.derivative(t - step, k - 1)) / (2.0 * step);
        EXPECT_LT(relativeError(curve.derivative(t, k), fd, scale), 1e-6)
            << "degree " << h << " order " << k << " t " << t;
      }
    }
  }
}

TEST(Bezier, DerivativeBeyondDegreeIsZero) {
  CurveSampler sampler(6);
  const Bezier curve = sampler.curve(3, 1.0);
  EXPECT_EQ(curve.derivative(0.3, 4), Vector3::Zero());
  const Bezier d = curve.derivativeCurve(4);
  EXPECT_EQ(d.degree(), 0);
  EXPECT_EQ(d.controlPoints().front(), Vector3::Zero());
  EXPECT_DOUBLE_EQ(curve.maxDerivativeNormBound(4), 0.0);
  EXPECT_DOUBLE_EQ(curve.energy(4), 0.0);
}

TEST(Bezier, DerivativeOfHighestOrderIsConstant) {
  // f^(h) = h! / T^h * Delta^h P_0.
  const Bezier curve(Points{Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1)},
                     2.0);
  const Vector3 expected =
      6.0 / 8.0 * (Vector3(0, 0, 1) - 3.0 * Vector3(0, 1, 0) + 3.0 * Vector3(1, 0, 0));
  EXPECT_TRUE(curve.derivative(0.0, 3).isApprox(expected));
  EXPECT_TRUE(curve.derivative(1.3, 3).isApprox(expected));
}

TEST(Bezier, DerivativeCurveMatchesDerivative) {
  CurveSampler sampler(7);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 1.3);
    for (int k = 0; k <= h; ++k) {
      const Bezier d = curve.derivativeCurve(k);
      EXPECT_EQ(d.degree(), h - k);
      EXPECT_DOUBLE_EQ(d.duration(), curve.duration());
      for (int s = 0; s <= 8; ++s) {
        const double t = 1.3 * s / 8.0;
        EXPECT_LT(relativeError(d.eval(t), curve.derivative(t, k), d.maxDerivativeNormBound(0)),
                  1e-12);
      }
    }
  }
}

TEST(Bezier, DerivativeNormBoundDominatesSampledMaximum) {
  CurveSampler sampler(8);
  for (int h = 1; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, sampler.uniform(0.5, 2.0));
    for (int k = 0; k <= std::min(h, 4); ++k) {
      const double sampled = curve.maxDerivativeNormSampled(k, 101);
      EXPECT_LE(sampled, curve.maxDerivativeNormBound(k) * (1.0 + 1e-12));
      EXPECT_GE(sampled, curve.derivative(0.0, k).norm());
      EXPECT_GE(sampled, curve.derivative(curve.duration(), k).norm());
    }
  }
}

TEST(Bezier, SampledMaximumRejectsFewerThanTwoSamples) {
  const Bezier curve(Points{Vector3::Zero(), Vector3::Ones()}, 1.0);
  EXPECT_THROW((void)curve.maxDerivativeNormSampled(0, 1), std::invalid_argument);
}

TEST(Bezier, SampledMaximumOfLineIsItsSpeed) {
  const Bezier line(Points{Vector3::Zero(), Vector3(3, 4, 0)}, 2.0);
  EXPECT_DOUBLE_EQ(line.maxDerivativeNormSampled(1, 2), 2.5);
  EXPECT_DOUBLE_EQ(line.maxDerivativeNormSampled(0, 7), 5.0);
}

TEST(Bezier, TimeScalingScalesDerivativesByInverseFactorPower) {
  CurveSampler sampler(9);
  for (int h = 1; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 1.5);
    for (const double factor : {0.5, 2.0, 3.7}) {
      const Bezier scaled = curve.timeScaled(factor);
      EXPECT_DOUBLE_EQ(scaled.duration(), 1.5 * factor);
      for (int k = 0; k <= std::min(h, 4); ++k) {
        for (int s = 0; s <= 5; ++s) {
          const double t = 1.5 * s / 5.0;
          const Vector3 expected = curve.derivative(t, k) / std::pow(factor, k);
          EXPECT_LT(relativeError(scaled.derivative(factor * t, k), expected, expected.norm()),
                    1e-12);
        }
      }
    }
  }
  EXPECT_THROW((void)sampler.curve(2, 1.0).timeScaled(0.0), std::invalid_argument);
}

TEST(Bezier, OrderElevationPreservesShape) {
  CurveSampler sampler(10);
  for (int h = 0; h <= 12; ++h) {
    const Bezier curve = sampler.curve(h, 2.0);
    for (int extra = 0; extra <= 5; ++extra) {
      const Bezier elevated = curve.elevated(h + extra);
      ASSERT_EQ(elevated.degree(), h + extra);
      EXPECT_EQ(elevated.controlPoints().front(), curve.controlPoints().front());
      EXPECT_TRUE(elevated.controlPoints().back().isApprox(curve.controlPoints().back()));
      for (int s = 0; s <= 20; ++s) {
        const double t = 2.0 * s / 20.0;
        EXPECT_LT((elevated.eval(t) - curve.eval(t)).norm(), 1e-12);
        for (int k = 1; k <= std::min(h, 3); ++k) {
          const Vector3 expected = curve.derivative(t, k);
          EXPECT_LT(relativeError(elevated.derivative(t, k), expected, expected.norm()), 1e-10);
        }
      }
    }
  }
}

TEST(Bezier, ElevationRejectsLowerDegree) {
  CurveSampler sampler(11);
  EXPECT_THROW((void)sampler.curve(4, 1.0).elevated(3), std::invalid_argument);
}

TEST(Bezier, SplitHalvesMatchTheOriginal) {
  CurveSampler sampler(12);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 2.0);
    const double cut = sampler.uniform(0.1, 1.9);
    const auto [left, right] = curve.split(cut);
    EXPECT_EQ(left.degree(), h);
    EXPECT_EQ(right.degree(), h);
    EXPECT_DOUBLE_EQ(left.duration(), cut);
    EXPECT_DOUBLE_EQ(right.duration(), 2.0 - cut);
    for (int s = 0; s <= 20; ++s) {
      const double t = 2.0 * s / 20.0;
      const Vector3 piece = t <= cut ? left.eval(t) : right.eval(t - cut);
      EXPECT_LT((piece - curve.eval(t)).norm(), 1e-12) << "degree " << h << " t " << t;
      for (int k = 1; k <= std::min(h, 3); ++k) {
        const Vector3 expected = curve.derivative(t, k);
        const Vector3 actual = t <= cut ? left.derivative(t, k) : right.derivative(t - cut, k);
        EXPECT_LT(relativeError(actual, expected, expected.norm()), 1e-9);
      }
    }
  }
}

TEST(Bezier, SplitRejectsTimesOutsideOpenInterval) {
  CurveSampler sampler(13);
  const Bezier curve = sampler.curve(3, 1.0);
  EXPECT_THROW((void)curve.split(0.0), std::invalid_argument);
  EXPECT_THROW((void)curve.split(1.0), std::invalid_argument);
  EXPECT_THROW((void)curve.split(-0.5), std::invalid_argument);
}

TEST(Bezier, EnergyMatchesGaussLegendreQuadrature) {
  CurveSampler sampler(14);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const double duration = sampler.uniform(0.5, 3.0);
    const Bezier curve = sampler.curve(h, duration);
    for (int k = 0; k <= std::min(h, 4); ++k) {
      const double expected = testing::integrate(
          [&](double t) { return curve.derivative(t, k).squaredNorm(); }, 0.0, duration);
      EXPECT_NEAR(curve.energy(k), expected, 1e-10 * std::max(1.0, expected))
          << "degree " << h << " order " << k;
    }
  }
}

TEST(Bezier, EnergyOfLineIsSquaredSpeedTimesDuration) {
  const Bezier line(Points{Vector3::Zero(), Vector3(3, 4, 0)}, 2.0);
  EXPECT_DOUBLE_EQ(line.energy(1), 6.25 * 2.0);
  EXPECT_DOUBLE_EQ(line.energy(2), 0.0);
}

TEST(Bezier, SupportsDegreesAboveScratchCapacity) {
  CurveSampler sampler(15);
  const Bezier curve = sampler.curve(40, 1.0);
  EXPECT_LT((curve.eval(0.3) - testing::bernsteinSum(curve, 0.3)).norm(), 1e-12);
  EXPECT_TRUE(curve.derivative(0.4, 2).isApprox(curve.derivativeCurve(2).eval(0.4), 1e-10));
}

}  // namespace
}  // namespace mrnav::splines
