#include "qp/qp.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/config.hpp"
#include "qp/backends.hpp"

namespace mrnav::qp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool allFinite(const SparseMatrix& m) {
  const double* values = m.valuePtr();
  const Eigen::Index nnz = m.nonZeros();
  for (Eigen::Index k = 0; k < nnz; ++k) {
    if (!std::isfinite(values[k])) {
      return false;
    }
  }
  return true;
}

// Returns an empty string when the problem is well formed, otherwise the first defect found.
std::string validateProblem(const Problem& p) {
  std::ostringstream out;
  const Eigen::Index n = p.linear.size();
  const Eigen::Index m = p.constraints.rows();
  if (n == 0) {
    return "problem has no variables";
  }
  if (p.hessian.rows() != n || p.hessian.cols() != n) {
    out << "hessian is " << p.hessian.rows() << "x" << p.hessian.cols() << ", expected " << n << "x"
        << n;
    return out.str();
  }
  if (p.constraints.cols() != n && !(m == 0 && p.constraints.cols() == 0)) {
    out << "constraints have " << p.constraints.cols() << " columns, expected " << n;
    return out.str();
  }
  if (p.lower.size() != m || p.upper.size() != m) {
    out << "row bounds have sizes " << p.lower.size() << "/" << p.upper.size() << ", expected "
        << m;
    return out.str();
  }
  if (p.var_lower.size() != n || p.var_upper.size() != n) {
    out << "variable bounds have sizes " << p.var_lower.size() << "/" << p.var_upper.size()
        << ", expected " << n;
    return out.str();
  }
  if (!p.linear.allFinite()) {
    return "linear term holds a non-finite value";
  }
  if (!allFinite(p.hessian)) {
    return "hessian holds a non-finite value";
  }
  if (!allFinite(p.constraints)) {
    return "constraint matrix holds a non-finite value";
  }
  const auto check_bounds = [&out](const VectorX& lo, const VectorX& up, const char* what) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      if (std::isnan(lo[i]) || std::isnan(up[i])) {
        out << what << " " << i << " has a NaN bound";
        return false;
      }
      if (lo[i] > up[i]) {
        out << what << " " << i << " has lower " << lo[i] << " > upper " << up[i];
        return false;
      }
      if (lo[i] == kInf || up[i] == -kInf) {
        out << what << " " << i << " has an unsatisfiable infinite bound";
        return false;
      }
    }
    return true;
  };
  if (!check_bounds(p.lower, p.upper, "row") ||
      !check_bounds(p.var_lower, p.var_upper, "variable")) {
    return out.str();
  }
  // Symmetry: both triangles must be stored (backends read one triangle only).
  const SparseMatrix asym = SparseMatrix(p.hessian.transpose()) - p.hessian;
  double scale = 1.0;
  for (Eigen::Index k = 0; k < p.hessian.nonZeros(); ++k) {
    scale = std::max(scale, std::abs(p.hessian.valuePtr()[k]));
  }
  for (Eigen::Index k = 0; k < asym.nonZeros(); ++k) {
    if (std::abs(asym.valuePtr()[k]) > 1e-9 * scale) {
      return "hessian is not symmetric (both triangles must be stored)";
    }
  }
  return {};
}

}  // namespace

double Problem::objective(const VectorX& x) const {
  return 0.5 * x.dot(hessian * x) + linear.dot(x);
}

double Problem::maxViolation(const VectorX& x) const {
  if (x.size() != linear.size()) {
    return kInf;
  }
  double worst = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      return kInf;
    }
    worst = std::max({worst, var_lower[i] - x[i], x[i] - var_upper[i]});
  }
  if (constraints.rows() > 0) {
    const VectorX ax = constraints * x;
    for (Eigen::Index i = 0; i < ax.size(); ++i) {
      worst = std::max({worst, lower[i] - ax[i], ax[i] - upper[i]});
    }
  }
  return worst;
}

ProblemBuilder::ProblemBuilder(int num_variables)
    : n_(num_variables),
      linear_(VectorX::Zero(std::max(num_variables, 0))),
      var_lower_(VectorX::Constant(std::max(num_variables, 0), -kInf)),
      var_upper_(VectorX::Constant(std::max(num_variables, 0), kInf)) {
  if (num_variables <= 0) {
    throw std::invalid_argument("qp::ProblemBuilder: num_variables must be > 0, got " +
                                std::to_string(num_variables));
  }
}

namespace {
void checkIndex(int i, int n, const char* where) {
  if (i < 0 || i >= n) {
    throw std::out_of_range(std::string("qp::ProblemBuilder::") + where + ": index " +
                            std::to_string(i) + " outside [0, " + std::to_string(n) + ")");
  }
}
}  // namespace

void ProblemBuilder::addHessian(int i, int j, double value) {
  checkIndex(i, n_, "addHessian");
  checkIndex(j, n_, "addHessian");
  hessian_.emplace_back(i, j, value);
  if (i != j) {
    hessian_.emplace_back(j, i, value);
  }
}

void ProblemBuilder::addHessianBlock(const std::vector<int>& index, const MatrixX& block) {
  const auto k = static_cast<Eigen::Index>(index.size());
  if (block.rows() != k || block.cols() != k) {
    throw std::invalid_argument("qp::ProblemBuilder::addHessianBlock: block is " +
                                std::to_string(block.rows()) + "x" + std::to_string(block.cols()) +
                                ", index has " + std::to_string(k) + " entries");
  }
  const double tol = 1e-9 * std::max(1.0, block.cwiseAbs().maxCoeff());
  if (k > 0 && (block - block.transpose()).cwiseAbs().maxCoeff() > tol) {
    throw std::invalid_argument("qp::ProblemBuilder::addHessianBlock: block is not symmetric");
  }
  for (int idx : index) {
    checkIndex(idx, n_, "addHessianBlock");
  }
  for (Eigen::Index a = 0; a < k; ++a) {
    for (Eigen::Index b = 0; b < k; ++b) {
      if (block(a, b) != 0.0) {
        hessian_.emplace_back(index[static_cast<std::size_t>(a)],
                              index[static_cast<std::size_t>(b)], block(a, b));
      }
    }
  }
}

void ProblemBuilder::addLinear(int i, double value) {
  checkIndex(i, n_, "addLinear");
  linear_[i] += value;
}

int ProblemBuilder::addRow(const std::vector<int>& index, const std::vector<double>& coeff,
                           double lower, double upper) {
  if (index.size() != coeff.size()) {
    throw std::invalid_argument("qp::ProblemBuilder::addRow: " + std::to_string(index.size()) +
                                " indices but " + std::to_string(coeff.size()) + " coefficients");
  }
  const int row = numConstraints();
  for (std::size_t k = 0; k < index.size(); ++k) {
    checkIndex(index[k], n_, "addRow");
    rows_.emplace_back(row, index[k], coeff[k]);
  }
  lower_.push_back(lower);
  upper_.push_back(upper);
  return row;
}

void ProblemBuilder::setBounds(int i, double lower, double upper) {
  checkIndex(i, n_, "setBounds");
  var_lower_[i] = lower;
  var_upper_[i] = upper;
}

Problem ProblemBuilder::build() const {
  Problem p;
  p.hessian.resize(n_, n_);
  p.hessian.setFromTriplets(hessian_.begin(), hessian_.end());
  p.hessian.makeCompressed();
  p.linear = linear_;
  const int m = numConstraints();
  p.constraints.resize(m, n_);
  p.constraints.setFromTriplets(rows_.begin(), rows_.end());
  p.constraints.makeCompressed();
  p.lower = Eigen::Map<const VectorX>(lower_.data(), m);
  p.upper = Eigen::Map<const VectorX>(upper_.data(), m);
  p.var_lower = var_lower_;
  p.var_upper = var_upper_;
  return p;
}

const char* toString(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kUnbounded:
      return "unbounded";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kTimeLimit:
      return "time_limit";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidProblem:
      return "invalid_problem";
  }
  return "unknown";
}

const char* toString(Backend b) {
  switch (b) {
    case Backend::kAlglibSparseIpm:
      return "alglib_sparse_ipm";
    case Backend::kAlglibDenseIpm:
      return "alglib_dense_ipm";
    case Backend::kAlglibDenseAul:
      return "alglib_dense_aul";
    case Backend::kMrnavIpm:
      return "mrnav_ipm";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, Backend& b) {
  return core::parseEnumByName(text, b,
                               {Backend::kAlglibSparseIpm, Backend::kAlglibDenseIpm,
                                Backend::kAlglibDenseAul, Backend::kMrnavIpm});
}

Result Solver::solve(const Problem& problem, const core::StopCondition& stop) const {
  const core::Stopwatch watch;
  Result result;
  const std::string defect = validateProblem(problem);
  if (!defect.empty()) {
    result.status = Status::kInvalidProblem;
    result.message = defect;
    result.solve_time_s = watch.elapsedS();
    return result;
  }
  try {
    result = doSolve(problem, stop);
  } catch (const std::exception& e) {
    result = Result();
    result.status = Status::kNumericalFailure;
    result.message = std::string("backend threw: ") + e.what();
  } catch (...) {
    result = Result();
    result.status = Status::kNumericalFailure;
    result.message = "backend threw an unknown exception";
  }
  if (result.solution.size() == problem.numVariables()) {
    result.objective = problem.objective(result.solution);
    result.max_violation = problem.maxViolation(result.solution);
    if (!std::isfinite(result.objective) || !std::isfinite(result.max_violation)) {
      if (result.status == Status::kOptimal) {
        result.status = Status::kNumericalFailure;
        result.message +=
            (result.message.empty() ? "" : "; ") + std::string("solution is not finite");
      }
    } else if (result.status == Status::kOptimal &&
               result.max_violation > settings_.feasibility_tolerance) {
      std::ostringstream out;
      out << "converged point violates constraints by " << result.max_violation
          << " > feasibility_tolerance " << settings_.feasibility_tolerance;
      result.status = Status::kNumericalFailure;
      result.message += (result.message.empty() ? "" : "; ") + out.str();
    }
  } else {
    if (result.status == Status::kOptimal) {
      result.status = Status::kNumericalFailure;
      result.message +=
          (result.message.empty() ? "" : "; ") + std::string("backend returned no solution");
    }
    result.solution.resize(0);
    result.objective = 0.0;
    result.max_violation = 0.0;
  }
  result.solve_time_s = watch.elapsedS();
  return result;
}

std::unique_ptr<Solver> makeSolver(const SolverSettings& settings) {
  if (!(settings.tolerance > 0.0) || !(settings.feasibility_tolerance > 0.0) ||
      settings.max_iterations < 0) {
    throw std::invalid_argument(
        "qp::makeSolver: tolerance and feasibility_tolerance must be > 0 and "
        "max_iterations >= 0");
  }
  switch (settings.backend) {
    case Backend::kAlglibSparseIpm:
    case Backend::kAlglibDenseIpm:
    case Backend::kAlglibDenseAul:
      return detail::makeAlglibSolver(settings);
    case Backend::kMrnavIpm:
      return detail::makeMrnavIpmSolver(settings);
  }
  throw std::invalid_argument("qp::makeSolver: unknown backend");
}

void SolverSettings::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  out.require(std::isfinite(tolerance) && tolerance > 0.0, joinPath(path, "tolerance"),
              "finite and > 0", tolerance);
  out.require(max_iterations >= 0, joinPath(path, "max_iterations"), ">= 0", max_iterations);
  out.require(std::isfinite(feasibility_tolerance) && feasibility_tolerance > 0.0,
              joinPath(path, "feasibility_tolerance"), "finite and > 0", feasibility_tolerance);
}

}  // namespace mrnav::qp
