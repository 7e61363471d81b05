#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spline_test_support.hpp"
#include "splines/bezier.hpp"

namespace mrnav::splines {
namespace {

using testing::CurveSampler;

constexpr int kMaxDegree = 15;

// One axis of a curve's control points as the vector p of Sec. 3.3.
VectorX axisOf(const Bezier& curve, int axis) {
  VectorX p(curve.degree() + 1);
  for (int i = 0; i <= curve.degree(); ++i) {
    p[i] = curve.controlPoints()[static_cast<std::size_t>(i)][axis];
  }
  return p;
}

TEST(LinearMaps, DerivativeControlPointsMatchDerivativeCurve) {
  CurveSampler sampler(21);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const double duration = sampler.uniform(0.5, 3.0);
    const Bezier curve = sampler.curve(h, duration);
    for (int k = 0; k <= h + 1; ++k) {
      const MatrixX d = linear_maps::derivativeControlPoints(h, k, duration);
      const Bezier expected = curve.derivativeCurve(k);
      ASSERT_EQ(d.rows(), expected.degree() + 1);
      ASSERT_EQ(d.cols(), h + 1);
      for (int axis = 0; axis < 3; ++axis) {
        const VectorX mapped = d * axisOf(curve, axis);
        const VectorX reference = axisOf(expected, axis);
        EXPECT_LE((mapped - reference).norm(), 1e-12 * std::max(1.0, reference.norm()))
            << "degree " << h << " order " << k;
      }
    }
  }
}

TEST(LinearMaps, DerivativeControlPointsOfZeroOrderIsIdentity) {
  EXPECT_TRUE(linear_maps::derivativeControlPoints(6, 0, 2.0).isIdentity());
}

TEST(LinearMaps, EvaluationRowMatchesDirectDerivative) {
  CurveSampler sampler(22);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const double duration = sampler.uniform(0.5, 3.0);
    const Bezier curve = sampler.curve(h, duration);
    for (int k = 0; k <= h + 1; ++k) {
      for (int s = 0; s <= 10; ++s) {
        const double t = duration * s / 10.0;
        const Eigen::RowVectorXd row = linear_maps::evaluation(h, k, t, duration);
        ASSERT_EQ(row.cols(), h + 1);
        const Vector3 direct = curve.derivative(t, k);
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_NEAR(row.dot(axisOf(curve, axis)), direct[axis],
                      1e-12 * std::max(1.0, curve.maxDerivativeNormBound(k)))
              << "degree " << h << " order " << k << " t " << t;
        }
      }
    }
  }
}

TEST(LinearMaps, EvaluationRowOfPositionIsBernsteinBasisPartitionOfUnity) {
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Eigen::RowVectorXd row = linear_maps::evaluation(h, 0, 0.37, 1.0);
    EXPECT_NEAR(row.sum(), 1.0, 1e-14);
    EXPECT_GE(row.minCoeff(), 0.0);
  }
}

TEST(LinearMaps, EnergyHessianMatchesGaussLegendreQuadrature) {
  CurveSampler sampler(23);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const double duration = sampler.uniform(0.5, 3.0);
    for (int k = 0; k <= std::min(h + 1, 5); ++k) {
      const MatrixX q = linear_maps::energyHessian(h, k, duration);
      ASSERT_EQ(q.rows(), h + 1);
      ASSERT_EQ(q.cols(), h + 1);
      // Independent reference: integral of r(t)' r(t) with r the (separately tested) rows.
      MatrixX reference = MatrixX::Zero(h + 1, h + 1);
      for (const auto& [t, w] : testing::gaussLegendre(40, 0.0, duration)) {
        const Eigen::RowVectorXd row = linear_maps::evaluation(h, k, t, duration);
        reference += w * row.transpose() * row;
      }
      EXPECT_LE((q - reference).norm(), 1e-10 * std::max(1.0, reference.norm()))
          << "degree " << h << " order " << k;
      const VectorX p = sampler.vector(h + 1);
      const Points points = [&] {
        Points out;
        for (int i = 0; i <= h; ++i) {
          out.push_back(Vector3(p[i], 0.0, 0.0));
        }
        return out;
      }();
      const Bezier curve(points, duration);
      const double integral = testing::integrate(
          [&](double t) { return curve.derivative(t, k).squaredNorm(); }, 0.0, duration);
      EXPECT_NEAR(p.dot(q * p), integral, 1e-10 * std::max(1.0, integral));
      EXPECT_NEAR(curve.energy(k), integral, 1e-10 * std::max(1.0, integral));
    }
  }
}

TEST(LinearMaps, EnergyHessianIsSymmetricPositiveSemidefinite) {
  for (int h = 0; h <= kMaxDegree; ++h) {
    for (int k = 0; k <= std::min(h, 4); ++k) {
      const MatrixX q = linear_maps::energyHessian(h, k, 1.3);
      EXPECT_EQ(q, q.transpose());
      const Eigen::SelfAdjointEigenSolver<MatrixX> eigen(q);
      EXPECT_GE(eigen.eigenvalues().minCoeff(),
                -1e-9 * std::max(1.0, eigen.eigenvalues().maxCoeff()));
    }
  }
}

TEST(LinearMaps, EnergyHessianScalesWithDurationPower) {
  for (int h = 1; h <= 10; ++h) {
    for (int k = 0; k <= std::min(h, 4); ++k) {
      const MatrixX unit = linear_maps::energyHessian(h, k, 1.0);
      const MatrixX scaled = linear_maps::energyHessian(h, k, 2.5);
      EXPECT_TRUE(scaled.isApprox(unit / std::pow(2.5, 2 * k - 1), 1e-12));
    }
  }
}

TEST(LinearMaps, EnergyHessianAnnihilatesPolynomialsBelowOrderK) {
  // Polynomials of degree < k have zero k-th derivative: constants and lines lie in the kernel.
  for (int h = 2; h <= kMaxDegree; ++h) {
    const MatrixX q = linear_maps::energyHessian(h, 2, 1.0);
    const VectorX constant = VectorX::Constant(h + 1, 3.0);
    const VectorX line = VectorX::LinSpaced(h + 1, -1.0, 2.0);  // equally spaced = linear in t
    EXPECT_LE((q * constant).norm(), 1e-9 * q.norm());
    EXPECT_LE((q * line).norm(), 1e-9 * q.norm());
  }
}

TEST(LinearMaps, ElevationMatrixMatchesElevatedCurve) {
  CurveSampler sampler(24);
  for (int h = 0; h <= kMaxDegree; ++h) {
    const Bezier curve = sampler.curve(h, 1.0);
    const MatrixX e = linear_maps::elevation(h);
    ASSERT_EQ(e.rows(), h + 2);
    ASSERT_EQ(e.cols(), h + 1);
    const Bezier elevated = curve.elevated(h + 1);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LE((e * axisOf(curve, axis) - axisOf(elevated, axis)).norm(), 1e-14);
    }
    EXPECT_LE((e.rowwise().sum() - VectorX::Ones(h + 2)).norm(), 1e-14);
  }
}

TEST(LinearMaps, RejectInvalidArguments) {
  EXPECT_THROW((void)linear_maps::derivativeControlPoints(-1, 0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::derivativeControlPoints(3, -1, 1.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::derivativeControlPoints(3, 1, 0.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::evaluation(3, 1, 0.5, -1.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::evaluation(-2, 1, 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::energyHessian(3, -1, 1.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::energyHessian(3, 1, 0.0), std::invalid_argument);
  EXPECT_THROW((void)linear_maps::elevation(-1), std::invalid_argument);
}

TEST(LinearMaps, MapsBeyondDegreeAreZeroWithDocumentedShape) {
  const MatrixX d = linear_maps::derivativeControlPoints(3, 4, 1.0);
  EXPECT_EQ(d.rows(), 1);
  EXPECT_EQ(d.cols(), 4);
  EXPECT_TRUE(d.isZero());
  EXPECT_TRUE(linear_maps::evaluation(3, 4, 0.5, 1.0).isZero());
  EXPECT_TRUE(linear_maps::energyHessian(3, 4, 1.0).isZero());
}

}  // namespace
}  // namespace mrnav::splines
