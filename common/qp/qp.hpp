#pragma once
/// Solver-agnostic convex quadratic programs (Sec. 3.2.2):
///   minimise 0.5 x'Hx + c'x  s.t.  lower <= A x <= upper,  var_lower <= x <= var_upper.
/// Equalities are rows with lower == upper; infinite bounds are +-infinity.

#include "core/stop_condition.hpp"
#include "core/types.hpp"

#include <Eigen/SparseCore>

#include <memory>
#include <string>
#include <vector>

namespace mrnav::qp {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;

/// A convex QP. `hessian` is symmetric (both triangles stored) and PSD; sizes must agree
/// (checked by Solver::solve, which returns Status::kInvalidProblem otherwise).
struct Problem {
  SparseMatrix hessian;        ///< n x n
  VectorX linear;              ///< n
  SparseMatrix constraints;    ///< m x n
  VectorX lower;               ///< m, may hold -inf
  VectorX upper;               ///< m, may hold +inf
  VectorX var_lower;           ///< n, may hold -inf
  VectorX var_upper;           ///< n, may hold +inf

  [[nodiscard]] int numVariables() const { return static_cast<int>(linear.size()); }
  [[nodiscard]] int numConstraints() const { return static_cast<int>(constraints.rows()); }
  /// 0.5 x'Hx + c'x.
  [[nodiscard]] double objective(const VectorX& x) const;
  /// Largest violation of any row or bound at x (0 when feasible).
  [[nodiscard]] double maxViolation(const VectorX& x) const;
};

/// Incremental, triplet-based construction of a Problem.
class ProblemBuilder {
 public:
  explicit ProblemBuilder(int num_variables);
  [[nodiscard]] int numVariables() const { return n_; }
  [[nodiscard]] int numConstraints() const { return static_cast<int>(lower_.size()); }
  /// Adds `value` to H(i, j) and H(j, i) (once when i == j), i.e. to the term 0.5 x'Hx.
  void addHessian(int i, int j, double value);
  /// Adds a dense block `block` to H at variable indices `index` (must be symmetric).
  void addHessianBlock(const std::vector<int>& index, const MatrixX& block);
  void addLinear(int i, double value);
  /// Adds the row lower <= sum coeff_k x_{index_k} <= upper; returns its row index.
  int addRow(const std::vector<int>& index, const std::vector<double>& coeff, double lower, double upper);
  void setBounds(int i, double lower, double upper);
  [[nodiscard]] Problem build() const;

 private:
  int n_;
  std::vector<Triplet> hessian_;
  VectorX linear_;
  std::vector<Triplet> rows_;
  std::vector<double> lower_;
  std::vector<double> upper_;
  VectorX var_lower_;
  VectorX var_upper_;
};

/// Outcome of a solve; only kOptimal guarantees `solution` satisfies the tolerances.
enum class Status {
  kOptimal,           ///< converged within tolerance
  kInfeasible,        ///< constraints proven or detected infeasible
  kUnbounded,         ///< objective unbounded below (dual infeasible)
  kIterationLimit,    ///< ran out of iterations
  kTimeLimit,         ///< stop condition requested a stop
  kNumericalFailure,  ///< solver broke down (ill-conditioning, NaN)
  kInvalidProblem,    ///< sizes inconsistent, NaN data, lower > upper
};
[[nodiscard]] const char* toString(Status s);

struct Result {
  Status status{Status::kNumericalFailure};
  VectorX solution;            ///< n; the best iterate even when not optimal (may be empty)
  double objective{0.0};
  int iterations{0};
  double solve_time_s{0.0};    ///< wall time of the solve call
  double max_violation{0.0};   ///< of `solution`
  std::string message;         ///< backend detail for diagnostics
};

/// Backends. See docs/qp.md for tolerances and measured speed.
enum class Backend {
  kAlglibSparseIpm,  ///< ALGLIB minqp sparse interior point (default)
  kAlglibDenseIpm,   ///< ALGLIB minqp dense interior point
  kAlglibDenseAul,   ///< ALGLIB minqp dense augmented Lagrangian
};
[[nodiscard]] const char* toString(Backend b);
[[nodiscard]] bool parseEnum(const std::string& text, Backend& b);

struct SolverSettings {
  Backend backend{Backend::kAlglibSparseIpm};
  /// Stopping tolerance on scaled primal/dual residuals and gap.
  double tolerance{1e-7};
  /// Iteration cap, 0 = backend default.
  int max_iterations{0};
  /// Accepted residual violation of a returned kOptimal solution [constraint units].
  double feasibility_tolerance{1e-6};
};

/// A QP solver (non-virtual public interface, Drake NVI): `solve` validates the problem, times
/// the call, computes the violation and never throws for solver-side failures.
class Solver {
 public:
  explicit Solver(SolverSettings settings) : settings_(settings) {}
  virtual ~Solver() = default;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  [[nodiscard]] Result solve(const Problem& problem,
                             const core::StopCondition& stop = core::StopCondition()) const;
  [[nodiscard]] const SolverSettings& settings() const { return settings_; }

 private:
  virtual Result doSolve(const Problem& problem, const core::StopCondition& stop) const = 0;
  SolverSettings settings_;
};

/// Creates the backend named in `settings`.
[[nodiscard]] std::unique_ptr<Solver> makeSolver(const SolverSettings& settings = SolverSettings());

}  // namespace mrnav::qp
