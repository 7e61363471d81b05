#include "qp/qp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace mrnav::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Dense copy of a problem with every row and finite variable bound as a row of G (for the
/// reference solvers below).
struct DenseRows {
  MatrixX g;
  VectorX lo;
  VectorX hi;
};

DenseRows denseRows(const Problem& p) {
  const int n = p.numVariables();
  const int m = p.numConstraints();
  std::vector<int> bounded;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(p.var_lower[i]) || std::isfinite(p.var_upper[i])) {
      bounded.push_back(i);
    }
  }
  const int rows = m + static_cast<int>(bounded.size());
  DenseRows d{MatrixX::Zero(rows, n), VectorX(rows), VectorX(rows)};
  if (m > 0) {
    d.g.topRows(m) = MatrixX(p.constraints);
    d.lo.head(m) = p.lower;
    d.hi.head(m) = p.upper;
  }
  for (std::size_t k = 0; k < bounded.size(); ++k) {
    const int r = m + static_cast<int>(k);
    d.g(r, bounded[k]) = 1.0;
    d.lo[r] = p.var_lower[bounded[k]];
    d.hi[r] = p.var_upper[bounded[k]];
  }
  return d;
}

/// Exact optimum of a tiny strictly convex QP by enumerating every active set (each row
/// inactive, at its lower or at its upper bound): the feasible stationary point with the
/// lowest objective is the optimum.
VectorX bruteForceOptimum(const Problem& p) {
  const MatrixX h(p.hessian);
  const int n = p.numVariables();
  const DenseRows d = denseRows(p);
  const auto rows = static_cast<int>(d.g.rows());
  double best = kInf;
  VectorX best_x;
  std::vector<int> state(static_cast<std::size_t>(rows), 0);
  while (true) {
    std::vector<int> active;
    std::vector<double> rhs;
    bool valid = true;
    for (int r = 0; r < rows; ++r) {
      const int s = state[static_cast<std::size_t>(r)];
      if (s == 1 || s == 2) {
        const double v = s == 1 ? d.lo[r] : d.hi[r];
        if (!std::isfinite(v) || (s == 2 && d.lo[r] == d.hi[r])) {
          valid = false;
          break;
        }
        active.push_back(r);
        rhs.push_back(v);
      }
    }
    if (valid && static_cast<int>(active.size()) <= n) {
      const auto k = static_cast<int>(active.size());
      MatrixX kkt = MatrixX::Zero(n + k, n + k);
      VectorX b = VectorX::Zero(n + k);
      kkt.topLeftCorner(n, n) = h;
      b.head(n) = -p.linear;
      for (int a = 0; a < k; ++a) {
        kkt.block(0, n + a, n, 1) = d.g.row(active[static_cast<std::size_t>(a)]).transpose();
        kkt.block(n + a, 0, 1, n) = d.g.row(active[static_cast<std::size_t>(a)]);
        b[n + a] = rhs[static_cast<std::size_t>(a)];
      }
      const Eigen::FullPivLU<MatrixX> lu(kkt);
      if (lu.isInvertible()) {
        const VectorX x = lu.solve(b).head(n);
        const VectorX gx = d.g * x;
        bool feasible = true;
        for (int r = 0; r < rows; ++r) {
          feasible = feasible && gx[r] >= d.lo[r] - 1e-9 && gx[r] <= d.hi[r] + 1e-9;
        }
        const double f = p.objective(x);
        if (feasible && f < best) {
          best = f;
          best_x = x;
        }
      }
    }
    int r = 0;
    while (r < rows && ++state[static_cast<std::size_t>(r)] == 3) {
      state[static_cast<std::size_t>(r)] = 0;
      ++r;
    }
    if (r == rows) {
      break;
    }
  }
  return best_x;
}

/// Largest KKT stationarity residual at x with the sign-constrained multipliers of the rows
/// active within `active_tol`, fitted by least squares; returns +inf when a multiplier has the
/// wrong sign beyond `sign_tol`.
double kktResidual(const Problem& p, const VectorX& x, double active_tol, double sign_tol) {
  const DenseRows d = denseRows(p);
  const VectorX grad = MatrixX(p.hessian) * x + p.linear;
  const VectorX gx = d.g * x;
  std::vector<VectorX> columns;
  std::vector<bool> free_sign;
  for (int r = 0; r < d.g.rows(); ++r) {
    const bool at_lo = std::abs(gx[r] - d.lo[r]) <= active_tol;
    const bool at_hi = std::abs(gx[r] - d.hi[r]) <= active_tol;
    if (at_lo && at_hi) {
      columns.emplace_back(d.g.row(r).transpose());
      free_sign.push_back(true);
    } else if (at_lo) {
      columns.emplace_back(d.g.row(r).transpose());
      free_sign.push_back(false);
    } else if (at_hi) {
      columns.emplace_back(-d.g.row(r).transpose());
      free_sign.push_back(false);
    }
  }
  if (columns.empty()) {
    return grad.lpNorm<Eigen::Infinity>();
  }
  MatrixX a(x.size(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = columns[k];
  }
  const VectorX lambda = a.colPivHouseholderQr().solve(grad);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (!free_sign[k] && lambda[static_cast<Eigen::Index>(k)] < -sign_tol) {
      return kInf;
    }
  }
  return (a * lambda - grad).lpNorm<Eigen::Infinity>();
}

/// Random strictly convex QP with `m` random sparse rows around a known feasible point
/// (two-sided, one-sided and equality rows) and a few variable bounds.
Problem randomProblem(int n, int m, int row_nnz, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> margin(0.05, 1.0);
  std::uniform_int_distribution<int> column(0, n - 1);
  std::uniform_int_distribution<int> kind(0, 5);
  ProblemBuilder b(n);
  MatrixX factor(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      factor(i, j) = normal(rng);
    }
  }
  MatrixX h = factor * factor.transpose() / n + 0.2 * MatrixX::Identity(n, n);
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    all[static_cast<std::size_t>(i)] = i;
    b.addLinear(i, 3.0 * normal(rng));
  }
  b.addHessianBlock(all, 0.5 * (h + h.transpose()));
  VectorX x0(n);
  for (int i = 0; i < n; ++i) {
    x0[i] = normal(rng);
  }
  for (int r = 0; r < m; ++r) {
    std::vector<int> idx;
    std::vector<double> coeff;
    double value = 0.0;
    for (int k = 0; k < row_nnz; ++k) {
      const int c = column(rng);
      const double a = normal(rng);
      idx.push_back(c);
      coeff.push_back(a);
      value += a * x0[c];
    }
    const int t = kind(rng);
    if (t == 0 && r < n / 3) {
      b.addRow(idx, coeff, value, value);
    } else if (t <= 2) {
      b.addRow(idx, coeff, -kInf, value + margin(rng));
    } else if (t == 3) {
      b.addRow(idx, coeff, value - margin(rng), kInf);
    } else {
      b.addRow(idx, coeff, value - margin(rng), value + margin(rng));
    }
  }
  for (int i = 0; i < n; i += 3) {
    b.setBounds(i, x0[i] - margin(rng), x0[i] + margin(rng));
  }
  return b.build();
}

class QpSolverTest : public ::testing::TestWithParam<Backend> {
 protected:
  [[nodiscard]] std::unique_ptr<Solver> solver() const {
    SolverSettings s;
    s.backend = GetParam();
    return makeSolver(s);
  }
  [[nodiscard]] Result solveChecked(const Problem& p) const {
    Result r;
    EXPECT_NO_THROW(r = solver()->solve(p));
    return r;
  }
};

TEST_P(QpSolverTest, UnconstrainedMatchesNewtonStep) {
  const int n = 6;
  ProblemBuilder b(n);
  MatrixX h(n, n);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      h(i, j) = normal(rng);
    }
  }
  h = h * h.transpose() + MatrixX::Identity(n, n);
  VectorX c(n);
  for (int i = 0; i < n; ++i) {
    c[i] = normal(rng);
    b.addLinear(i, c[i]);
  }
  b.addHessianBlock({0, 1, 2, 3, 4, 5}, h);
  const Result r = solveChecked(b.build());
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  const VectorX expected = h.ldlt().solve(-c);
  EXPECT_LT((r.solution - expected).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_GE(r.solve_time_s, 0.0);
}

TEST_P(QpSolverTest, EqualityOnlyMatchesAnalyticKkt) {
  // min 0.5 |x|^2 + c'x  s.t.  E x = d  =>  x = -c + E'(E E')^{-1}(d + E c).
  ProblemBuilder b(4);
  const VectorX c = (VectorX(4) << 1.0, -2.0, 0.5, 3.0).finished();
  MatrixX e(2, 4);
  e << 1.0, 1.0, 1.0, 1.0, 1.0, -1.0, 2.0, 0.0;
  const VectorX d = (VectorX(2) << 1.0, -0.5).finished();
  for (int i = 0; i < 4; ++i) {
    b.addHessian(i, i, 1.0);
    b.addLinear(i, c[i]);
  }
  b.addRow({0, 1, 2, 3}, {1.0, 1.0, 1.0, 1.0}, d[0], d[0]);
  b.addRow({0, 1, 2}, {1.0, -1.0, 2.0}, d[1], d[1]);
  const Result r = solveChecked(b.build());
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  const VectorX expected = -c + e.transpose() * (e * e.transpose()).ldlt().solve(d + e * c);
  EXPECT_LT((r.solution - expected).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LE(r.max_violation, 1e-6);
}

TEST_P(QpSolverTest, BoxBoundedSeparableIsClamped) {
  // min sum 0.5 w_i x_i^2 - g_i x_i on a box: x_i = clamp(g_i / w_i, lo_i, hi_i).
  const std::vector<double> w{1.0, 2.0, 4.0, 0.5, 3.0};
  const std::vector<double> g{3.0, -5.0, 1.0, 0.2, -0.3};
  const std::vector<double> lo{-1.0, -1.0, -1.0, -kInf, 0.0};
  const std::vector<double> hi{1.0, 1.0, 1.0, 0.3, kInf};
  ProblemBuilder b(5);
  for (int i = 0; i < 5; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b.addHessian(i, i, w[k]);
    b.addLinear(i, -g[k]);
    b.setBounds(i, lo[k], hi[k]);
  }
  const Result r = solveChecked(b.build());
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  for (int i = 0; i < 5; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(r.solution[i], std::clamp(g[k] / w[k], lo[k], hi[k]), 1e-5) << "variable " << i;
  }
  EXPECT_LE(r.max_violation, 1e-6);
}

TEST_P(QpSolverTest, RegularisedLpReachesVertex) {
  // max x + y  s.t.  x + 2y <= 4, 3x + y <= 6, x, y >= 0: vertex (1.6, 1.2); a 1e-4
  // regulariser moves the optimum by less than 1e-3.
  ProblemBuilder b(2);
  b.addHessian(0, 0, 1e-4);
  b.addHessian(1, 1, 1e-4);
  b.addLinear(0, -1.0);
  b.addLinear(1, -1.0);
  b.addRow({0, 1}, {1.0, 2.0}, -kInf, 4.0);
  b.addRow({0, 1}, {3.0, 1.0}, -kInf, 6.0);
  b.setBounds(0, 0.0, kInf);
  b.setBounds(1, 0.0, kInf);
  const Problem p = b.build();
  const Result r = solveChecked(p);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.solution[0], 1.6, 1e-3);
  EXPECT_NEAR(r.solution[1], 1.2, 1e-3);
  EXPECT_LT((r.solution - bruteForceOptimum(p)).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LE(r.max_violation, 1e-6);
}

TEST_P(QpSolverTest, PureLpWithoutHessian) {
  // min -x - y on the same polytope with an explicit box: the vertex (1.6, 1.2) is unique.
  ProblemBuilder b(2);
  b.addLinear(0, -1.0);
  b.addLinear(1, -1.0);
  b.addRow({0, 1}, {1.0, 2.0}, -kInf, 4.0);
  b.addRow({0, 1}, {3.0, 1.0}, -kInf, 6.0);
  b.setBounds(0, 0.0, 10.0);
  b.setBounds(1, 0.0, 10.0);
  const Result r = solveChecked(b.build());
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.solution[0], 1.6, 1e-5);
  EXPECT_NEAR(r.solution[1], 1.2, 1e-5);
}

TEST_P(QpSolverTest, RandomTinyQpsMatchActiveSetEnumeration) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Problem p = randomProblem(3, 4, 2, seed);
    const VectorX expected = bruteForceOptimum(p);
    ASSERT_EQ(expected.size(), 3) << "seed " << seed;
    const Result r = solveChecked(p);
    ASSERT_EQ(r.status, Status::kOptimal) << "seed " << seed << ": " << r.message;
    EXPECT_LT((r.solution - expected).lpNorm<Eigen::Infinity>(), 1e-4) << "seed " << seed;
    EXPECT_NEAR(r.objective, p.objective(expected), 1e-6 * (1.0 + std::abs(r.objective))) << "seed " << seed;
    EXPECT_LE(r.max_violation, 1e-6) << "seed " << seed;
  }
}

TEST_P(QpSolverTest, RandomSparseQpsSatisfyKkt) {
  for (unsigned seed = 20; seed < 24; ++seed) {
    const Problem p = randomProblem(30, 90, 4, seed);
    const Result r = solveChecked(p);
    ASSERT_EQ(r.status, Status::kOptimal) << "seed " << seed << ": " << r.message;
    EXPECT_LE(r.max_violation, 1e-6) << "seed " << seed;
    EXPECT_LT(kktResidual(p, r.solution, 1e-5, 1e-4), 1e-4) << "seed " << seed;
  }
}

TEST_P(QpSolverTest, ContradictoryRowsAreInfeasible) {
  ProblemBuilder b(2);
  b.addHessian(0, 0, 1.0);
  b.addHessian(1, 1, 1.0);
  b.addLinear(1, 1.0);
  b.addRow({0}, {1.0}, -kInf, 0.0);
  b.addRow({0}, {1.0}, 1.0, kInf);
  const Result r = solveChecked(b.build());
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
}

TEST_P(QpSolverTest, InfeasibleEqualitiesAreNotOptimal) {
  ProblemBuilder b(3);
  for (int i = 0; i < 3; ++i) {
    b.addHessian(i, i, 1.0);
  }
  b.addRow({0, 1}, {1.0, 1.0}, 1.0, 1.0);
  b.addRow({0, 1}, {1.0, 1.0}, 2.0, 2.0);
  b.addRow({2}, {1.0}, -kInf, 5.0);
  const Result r = solveChecked(b.build());
  EXPECT_NE(r.status, Status::kOptimal) << r.message;
}

TEST_P(QpSolverTest, BoxAndEqualityConflictIsInfeasible) {
  ProblemBuilder b(2);
  b.addHessian(0, 0, 1.0);
  b.addHessian(1, 1, 1.0);
  b.addRow({0, 1}, {1.0, 1.0}, 3.0, 3.0);
  b.setBounds(0, 0.0, 1.0);
  b.setBounds(1, 0.0, 1.0);
  const Result r = solveChecked(b.build());
  EXPECT_EQ(r.status, Status::kInfeasible) << r.message;
}

TEST_P(QpSolverTest, UnboundedLpIsNotOptimal) {
  // min -x0 + x1 with x0 >= 0 only: the objective decreases without bound along x0.
  ProblemBuilder b(2);
  b.addLinear(0, -1.0);
  b.addHessian(1, 1, 1.0);
  b.setBounds(0, 0.0, kInf);
  b.addRow({0, 1}, {1.0, 1.0}, -1.0, kInf);
  const Result r = solveChecked(b.build());
  if (GetParam() == Backend::kAlglibDenseAul) {
    // Known limitation (docs/qp.md): DENSE-AUL stops with a success code along an unbounded
    // direction; it is meant for problems known to be bounded.
    return;
  }
  EXPECT_NE(r.status, Status::kOptimal) << r.message;
  if (GetParam() == Backend::kMrnavIpm) {
    EXPECT_EQ(r.status, Status::kUnbounded) << r.message;
  }
}

TEST_P(QpSolverTest, RedundantEqualitiesFixedVariablesAndFreeRowsAreHandled) {
  // min |x - (1, 2, 3, 4)|^2 with x0 + x1 = 2 stated twice (once scaled), x3 fixed to 0.5 by
  // its bounds and a row without finite bounds: x = (0.5, 1.5, 3, 0.5).
  ProblemBuilder b(4);
  for (int i = 0; i < 4; ++i) {
    b.addHessian(i, i, 2.0);
    b.addLinear(i, -2.0 * (i + 1));
  }
  b.addRow({0, 1}, {1.0, 1.0}, 2.0, 2.0);
  b.addRow({0, 1}, {3.0, 3.0}, 6.0, 6.0);
  b.addRow({0, 2}, {1.0, 1.0}, -kInf, kInf);
  b.setBounds(3, 0.5, 0.5);
  const Result r = solveChecked(b.build());
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  const VectorX expected = (VectorX(4) << 0.5, 1.5, 3.0, 0.5).finished();
  EXPECT_LT((r.solution - expected).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LE(r.max_violation, 1e-6);
}

TEST_P(QpSolverTest, BadlyScaledRowsStillMeetAbsoluteTolerance) {
  // Rows and variables spanning eight orders of magnitude; the optimum is a vertex.
  ProblemBuilder b(3);
  b.addHessian(0, 0, 1e-2);
  b.addHessian(1, 1, 1e2);
  b.addHessian(2, 2, 1.0);
  b.addLinear(0, -1.0);
  b.addLinear(1, -1e3);
  b.addLinear(2, -1.0);
  b.addRow({0, 1}, {1e3, 1e-1}, -kInf, 2e3);
  b.addRow({1, 2}, {1e-4, 1e-4}, -kInf, 1e-4);
  b.setBounds(0, -1e3, 1e3);
  const Problem p = b.build();
  const Result r = solveChecked(p);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_LT((r.solution - bruteForceOptimum(p)).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST_P(QpSolverTest, InvalidProblemsAreRejected) {
  ProblemBuilder b(2);
  b.addHessian(0, 0, 1.0);
  b.addHessian(1, 1, 1.0);
  b.addRow({0, 1}, {1.0, 1.0}, 0.0, 1.0);
  const Problem good = b.build();
  ASSERT_EQ(solveChecked(good).status, Status::kOptimal);

  std::vector<Problem> bad(8, good);
  bad[0].linear = VectorX::Zero(3);
  bad[1].upper = VectorX::Zero(2);
  bad[2].var_lower = VectorX::Zero(1);
  bad[3].linear[1] = std::numeric_limits<double>::quiet_NaN();
  bad[4].constraints.coeffRef(0, 1) = std::numeric_limits<double>::quiet_NaN();
  bad[5].lower[0] = 2.0;
  bad[6].var_lower[0] = 1.0;
  bad[6].var_upper[0] = -1.0;
  bad[7].hessian.coeffRef(0, 1) = 0.5;  // lower triangle missing: not symmetric
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const Result r = solveChecked(bad[k]);
    EXPECT_EQ(r.status, Status::kInvalidProblem) << "case " << k;
    EXPECT_FALSE(r.message.empty()) << "case " << k;
  }
  Problem empty;
  EXPECT_EQ(solveChecked(empty).status, Status::kInvalidProblem);
}

TEST_P(QpSolverTest, ExpiredDeadlineReturnsTimeLimit) {
  const Problem p = randomProblem(30, 90, 4, 3);
  Result r;
  const auto stop = core::StopCondition::deadline(core::StopCondition::Clock::now() - std::chrono::seconds(1));
  EXPECT_NO_THROW(r = solver()->solve(p, stop));
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
}

TEST_P(QpSolverTest, NonconvexProblemDoesNotThrow) {
  ProblemBuilder b(2);
  b.addHessian(0, 0, -1.0);
  b.addHessian(1, 1, 1.0);
  b.setBounds(0, -1.0, 1.0);
  b.setBounds(1, -1.0, 1.0);
  b.addLinear(0, 0.1);
  Result r;
  EXPECT_NO_THROW(r = solver()->solve(b.build()));
  if (r.status == Status::kOptimal) {
    EXPECT_LE(r.max_violation, 1e-6);
  }
}

TEST_P(QpSolverTest, RepeatedSolvesAgree) {
  const Problem p = randomProblem(30, 90, 4, 5);
  const auto s = solver();
  const Result a = s->solve(p);
  const Result b = s->solve(p);
  ASSERT_EQ(a.status, Status::kOptimal) << a.message;
  ASSERT_EQ(b.status, Status::kOptimal) << b.message;
  EXPECT_LT((a.solution - b.solution).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(MrnavIpm, IterationCapIsHonoured) {
  SolverSettings s;
  s.backend = Backend::kMrnavIpm;
  s.max_iterations = 2;
  const Result r = makeSolver(s)->solve(randomProblem(30, 90, 4, 11));
  EXPECT_EQ(r.status, Status::kIterationLimit) << r.message;
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.solution.size(), 30);
}

TEST(MrnavIpm, RaisedCancelFlagStopsTheSolve) {
  auto flag = std::make_shared<std::atomic<bool>>(true);
  SolverSettings s;
  s.backend = Backend::kMrnavIpm;
  const Result r = makeSolver(s)->solve(randomProblem(30, 90, 4, 12), core::StopCondition::cancelFlag(flag));
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.message;
}

TEST(MrnavIpm, TightToleranceReachesActiveSetOptimumClosely) {
  SolverSettings s;
  s.backend = Backend::kMrnavIpm;
  s.tolerance = 1e-10;
  const auto solver = makeSolver(s);
  for (unsigned seed = 30; seed < 36; ++seed) {
    const Problem p = randomProblem(3, 5, 2, seed);
    const Result r = solver->solve(p);
    ASSERT_EQ(r.status, Status::kOptimal) << "seed " << seed << ": " << r.message;
    EXPECT_LT((r.solution - bruteForceOptimum(p)).lpNorm<Eigen::Infinity>(), 1e-7) << "seed " << seed;
  }
}

/// "alglib_sparse_ipm" -> "AlglibSparseIpm" (test names must be alphanumeric).
std::string backendTestName(const ::testing::TestParamInfo<Backend>& param_info) {
  std::string out;
  bool upper = true;
  for (const char ch : std::string(toString(param_info.param))) {
    if (ch == '_') {
      upper = true;
    } else {
      out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
      upper = false;
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllBackends, QpSolverTest,
                         ::testing::Values(Backend::kAlglibSparseIpm, Backend::kAlglibDenseIpm,
                                           Backend::kAlglibDenseAul, Backend::kMrnavIpm),
                         backendTestName);

}  // namespace
}  // namespace mrnav::qp
