// QP kernel benchmark: the RLSS trajectory QP (Sec. 3.2.2) on every backend, in one run.

#include "qp/qp.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using mrnav::MatrixX;
using mrnav::Vector3;
using mrnav::VectorX;
namespace qp = mrnav::qp;

constexpr int kDegree = 12;
constexpr int kPieces = 6;
constexpr int kPointsPerPiece = kDegree + 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) {
    r = r * (n - k + i) / i;
  }
  return r;
}

/// (h-k+1) x (h+1) map from Bezier control points to the k-th derivative's control points.
MatrixX derivativeMap(int degree, int k, double duration) {
  MatrixX d = MatrixX::Identity(degree + 1, degree + 1);
  for (int order = 0; order < k; ++order) {
    const int h = degree - order;
    MatrixX step = MatrixX::Zero(h, h + 1);
    for (int i = 0; i < h; ++i) {
      step(i, i) = -h / duration;
      step(i, i + 1) = h / duration;
    }
    d = step * d;
  }
  return d;
}

/// Bernstein basis of degree h at t in [0, T].
VectorX bernstein(int degree, double t, double duration) {
  const double u = t / duration;
  VectorX b(degree + 1);
  for (int i = 0; i <= degree; ++i) {
    b[i] = binomial(degree, i) * std::pow(u, i) * std::pow(1.0 - u, degree - i);
  }
  return b;
}

/// Q with p'Qp = integral_0^T (f^(k))^2 dt (Bernstein Gram matrix of the derivative curve).
MatrixX energyMap(int degree, int k, double duration) {
  const int m = degree - k;
  MatrixX gram(m + 1, m + 1);
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; j <= m; ++j) {
      gram(i, j) = duration * binomial(m, i) * binomial(m, j) / ((2 * m + 1) * binomial(2 * m, i + j));
    }
  }
  const MatrixX d = derivativeMap(degree, k, duration);
  return d.transpose() * gram * d;
}

int var(int piece, int axis, int point) { return (piece * 3 + axis) * kPointsPerPiece + point; }

/// RLSS-shaped QP: 6 pieces of degree 12 in 3D, velocity and acceleration energy (weights 2.0 and
/// 2.8), end-point deviation costs, initial state and C^2 continuity equalities, `rows` random
/// hyperplane rows built around a feasible straight-line trajectory, workspace bounds. With
/// `sampled_rows` each hyperplane row constrains a curve sample (13 points x 3 axes per row);
/// otherwise it constrains one control point (3 non-zeros, the RLSS safe-polytope form).
qp::Problem trajectoryProblem(int rows, bool sampled_rows, unsigned seed) {
  const std::array<double, kPieces> durations{0.11, 1.0, 1.0, 1.0, 1.0, 1.0};
  // theta_i of the RLSS defaults (Sec. 4.6: 0, 150, 240, 300, last repeats).
  const std::array<double, kPieces> end_weights{0.0, 150.0, 240.0, 300.0, 300.0, 300.0};
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> margin(0.02, 0.6);
  std::uniform_int_distribution<int> piece_pick(0, kPieces - 1);
  std::uniform_int_distribution<int> point_pick(0, kDegree);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  const Vector3 start(0.0, 0.0, 1.0);
  const Vector3 velocity(1.2, 0.4, 0.1);
  const auto line = [&](double t) -> Vector3 { return start + velocity * t; };
  std::array<double, kPieces + 1> t0{};
  for (int j = 0; j < kPieces; ++j) {
    t0[j + 1] = t0[j] + durations[j];
  }

  qp::ProblemBuilder b(kPieces * 3 * kPointsPerPiece);
  std::vector<int> idx(kPointsPerPiece);
  for (int j = 0; j < kPieces; ++j) {
    const MatrixX energy = 2.0 * (2.0 * energyMap(kDegree, 1, durations[j]) + 2.8 * energyMap(kDegree, 2, durations[j]));
    // The goal lies off the feasible line so the hyperplanes become active.
    const Vector3 target = line(t0[j + 1]) + Vector3(0.8, -1.5, 0.6);
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < kPointsPerPiece; ++k) {
        idx[k] = var(j, a, k);
      }
      b.addHessianBlock(idx, energy);
      const int last = var(j, a, kDegree);
      b.addHessian(last, last, 2.0 * end_weights[j]);
      b.addLinear(last, -2.0 * end_weights[j] * target[a]);
      for (int k = 0; k < kPointsPerPiece; ++k) {
        b.setBounds(var(j, a, k), -10.0, 10.0);
      }
    }
  }

  // Initial position, velocity and acceleration.
  const std::array<Vector3, 3> initial{start, velocity, Vector3::Zero()};
  for (int k = 0; k <= 2; ++k) {
    const MatrixX d = derivativeMap(kDegree, k, durations[0]);
    for (int a = 0; a < 3; ++a) {
      std::vector<int> i;
      std::vector<double> c;
      for (int p = 0; p < kPointsPerPiece; ++p) {
        if (d(0, p) != 0.0) {
          i.push_back(var(0, a, p));
          c.push_back(d(0, p));
        }
      }
      b.addRow(i, c, initial[k][a], initial[k][a]);
    }
  }
  // C^2 continuity between consecutive pieces.
  for (int j = 0; j + 1 < kPieces; ++j) {
    for (int k = 0; k <= 2; ++k) {
      const MatrixX d_end = derivativeMap(kDegree, k, durations[j]);
      const MatrixX d_start = derivativeMap(kDegree, k, durations[j + 1]);
      for (int a = 0; a < 3; ++a) {
        std::vector<int> i;
        std::vector<double> c;
        for (int p = 0; p < kPointsPerPiece; ++p) {
          if (d_end(d_end.rows() - 1, p) != 0.0) {
            i.push_back(var(j, a, p));
            c.push_back(d_end(d_end.rows() - 1, p));
          }
          if (d_start(0, p) != 0.0) {
            i.push_back(var(j + 1, a, p));
            c.push_back(-d_start(0, p));
          }
        }
        b.addRow(i, c, 0.0, 0.0);
      }
    }
  }
  // Hyperplanes n'f <= n'f_line + margin around the straight line (feasible by construction).
  for (int r = 0; r < rows; ++r) {
    const int j = piece_pick(rng);
    Vector3 normal_dir(normal(rng), normal(rng), normal(rng));
    normal_dir.normalize();
    std::vector<int> i;
    std::vector<double> c;
    double reference = 0.0;
    if (sampled_rows) {
      const double t = unit(rng) * durations[j];
      const VectorX basis = bernstein(kDegree, t, durations[j]);
      for (int a = 0; a < 3; ++a) {
        for (int p = 0; p < kPointsPerPiece; ++p) {
          i.push_back(var(j, a, p));
          c.push_back(normal_dir[a] * basis[p]);
        }
      }
      reference = normal_dir.dot(line(t0[j] + t));
    } else {
      const int p = point_pick(rng);
      for (int a = 0; a < 3; ++a) {
        i.push_back(var(j, a, p));
        c.push_back(normal_dir[a]);
      }
      // Control points of the straight line are uniformly spaced samples of it.
      reference = normal_dir.dot(line(t0[j] + durations[j] * p / kDegree));
    }
    b.addRow(i, c, -kInf, reference + margin(rng));
  }
  return b.build();
}

void runTrajectoryQp(benchmark::State& state, bool sampled_rows) {
  const auto backend = static_cast<qp::Backend>(state.range(0));
  const qp::Problem problem = trajectoryProblem(1000, sampled_rows, 42);
  qp::SolverSettings settings;
  settings.backend = backend;
  const auto solver = qp::makeSolver(settings);
  qp::Result result;
  for (auto _ : state) {
    result = solver->solve(problem);
    benchmark::DoNotOptimize(result.solution.data());
  }
  if (result.status != qp::Status::kOptimal) {
    state.SkipWithError((std::string("not optimal: ") + qp::toString(result.status) + " " + result.message).c_str());
    return;
  }
  state.SetLabel(qp::toString(backend));
  state.counters["iterations"] = result.iterations;
  state.counters["max_violation"] = result.max_violation;
  state.counters["objective"] = result.objective;
}

/// Hyperplane rows on curve samples: every row touches 13 control points x 3 axes.
void BM_TrajectoryQp(benchmark::State& state) { runTrajectoryQp(state, true); }
/// Hyperplane rows on single control points (the RLSS safe-polytope form, 3 non-zeros a row).
void BM_TrajectoryQpControlPoints(benchmark::State& state) { runTrajectoryQp(state, false); }

void allBackends(benchmark::internal::Benchmark* b) {
  for (qp::Backend backend : {qp::Backend::kMrnavIpm, qp::Backend::kAlglibSparseIpm, qp::Backend::kAlglibDenseIpm,
                              qp::Backend::kAlglibDenseAul}) {
    b->Arg(static_cast<int>(backend));
  }
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_TrajectoryQp)->Apply(allBackends);
BENCHMARK(BM_TrajectoryQpControlPoints)->Apply(allBackends);
