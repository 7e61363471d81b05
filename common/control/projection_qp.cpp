#include "control/projection_qp.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

namespace mrnav::control {

const char* toString(ProjectionStatus s) {
  switch (s) {
    case ProjectionStatus::kOptimal:
      return "optimal";
    case ProjectionStatus::kInfeasible:
      return "infeasible";
    case ProjectionStatus::kIterationLimit:
      return "iteration_limit";
    case ProjectionStatus::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

namespace {

/// A row whose normal is within asin(1e-5) of the span of the active normals counts as dependent
/// on them (|z|^2 <= 1e-10 |n|^2): it keeps the Gram matrix of the active set well conditioned.
constexpr double kDependence = 1e-10;
/// Largest violation, as a distance, of any row (active ones included) accepted at the end.
constexpr double kFinalCheck = 1e-7;

/// Active set in the ">=" form of Goldfarb-Idnani: n_j'x >= c_j with n_j = -a_j.
struct ActiveSet {
  int size{0};
  std::array<int, 3> index{-1, -1, -1};
  std::array<double, 3> u{};
  Matrix3 normals{Matrix3::Zero()};  // columns 0 .. size-1

  void drop(int k) {
    for (int j = k; j + 1 < size; ++j) {
      index[j] = index[j + 1];
      u[j] = u[j + 1];
      normals.col(j) = normals.col(j + 1);
    }
    --size;
  }
};

/// Primal step direction z = (I - N (N'N)^-1 N') n and dual direction r = (N'N)^-1 N' n.
void directions(const ActiveSet& a, const Vector3& n, Vector3& z, Eigen::Vector3d& r) {
  r.setZero();
  if (a.size == 0) {
    z = n;
    return;
  }
  const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> nn = a.normals.leftCols(a.size);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> gram = nn.transpose() * nn;
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> rhs = nn.transpose() * n;
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> sol = gram.ldlt().solve(rhs);
  r.head(a.size) = sol;
  z = n - nn * sol;
}

}  // namespace

ProjectionResult projectOntoPolyhedron(const Vector3& target, const std::vector<HalfSpace>& rows, double tolerance,
                                       int max_iterations) {
  const int m = static_cast<int>(rows.size());
  const int cap = max_iterations > 0 ? max_iterations : 8 * (m + 3);
  ProjectionResult result;
  Vector3 x = target;
  ActiveSet active;
  int steps = 0;
  while (true) {
    // Most violated row, measured as a distance.
    int p = -1;
    double worst = tolerance;
    for (int k = 0; k < m; ++k) {
      const double norm = rows[k].normal.norm();
      if (norm == 0.0) {
        continue;
      }
      const double violation = (rows[k].normal.dot(x) - rows[k].bound) / norm;
      if (violation > worst) {
        bool is_active = false;
        for (int j = 0; j < active.size; ++j) {
          is_active = is_active || active.index[j] == k;
        }
        if (!is_active) {
          worst = violation;
          p = k;
        }
      }
    }
    if (p < 0) {
      result.status = ProjectionStatus::kOptimal;
      break;
    }
    const Vector3 n = -rows[p].normal;
    const double c = -rows[p].bound;
    double u_p = 0.0;
    bool added = false;
    while (!added) {
      if (++steps > cap) {
        result.status = ProjectionStatus::kIterationLimit;
        result.x = x;
        result.iterations = steps;
        return result;
      }
      Vector3 z;
      Eigen::Vector3d r;
      directions(active, n, z, r);
      // Largest dual step keeping the active multipliers non-negative.
      double t_dual = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int j = 0; j < active.size; ++j) {
        if (r[j] > 0.0) {
          const double t = active.u[j] / r[j];
          if (t < t_dual) {
            t_dual = t;
            drop = j;
          }
        }
      }
      const double zz = z.squaredNorm();
      if (active.size == 3 || zz <= kDependence * n.squaredNorm()) {
        // n is a combination of the active normals: only the dual moves.
        if (drop < 0) {
          result.status = ProjectionStatus::kInfeasible;
          result.x = x;
          result.iterations = steps;
          return result;
        }
        for (int j = 0; j < active.size; ++j) {
          active.u[j] -= t_dual * r[j];
        }
        u_p += t_dual;
        active.drop(drop);
        continue;
      }
      const double t_primal = (c - n.dot(x)) / zz;
      const double t = std::min(t_primal, t_dual);
      x += t * z;
      for (int j = 0; j < active.size; ++j) {
        active.u[j] -= t * r[j];
      }
      u_p += t;
      if (t_primal <= t_dual) {
        active.index[active.size] = p;
        active.u[active.size] = u_p;
        active.normals.col(active.size) = n;
        ++active.size;
        added = true;
      } else {
        active.drop(drop);
      }
    }
  }
  result.x = x;
  result.iterations = steps;
  for (const HalfSpace& row : rows) {
    const double norm = row.normal.norm();
    if (norm > 0.0 && row.normal.dot(x) - row.bound > std::max(tolerance, kFinalCheck) * norm) {
      result.status = ProjectionStatus::kNumericalFailure;
      return result;
    }
  }
  result.num_active = active.size;
  for (int j = 0; j < active.size; ++j) {
    result.active[j] = active.index[j];
    result.multipliers[j] = std::max(0.0, active.u[j]);
  }
  return result;
}

}  // namespace mrnav::control
