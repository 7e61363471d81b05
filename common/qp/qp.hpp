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

namespace mrnav::core {
class Violations;
}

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

/// Incremental, triplet-based construction of a Problem (duplicate entries are summed). Every
/// index must lie in [0, numVariables()) (std::out_of_range otherwise); values are not checked
/// here but by Solver::solve.
class ProblemBuilder {
 public:
  /// All bounds free, H = 0, c = 0; throws std::invalid_argument unless num_variables > 0.
  explicit ProblemBuilder(int num_variables);
  [[nodiscard]] int numVariables() const { return n_; }
  [[nodiscard]] int numConstraints() const { return static_cast<int>(lower_.size()); }
  /// Adds `value` to H(i, j) and H(j, i) (once when i == j), i.e. to the term 0.5 x'Hx.
  void addHessian(int i, int j, double value);
  /// Adds a dense block `block` to H at variable indices `index` (must be symmetric and
  /// index.size() square, std::invalid_argument otherwise).
  void addHessianBlock(const std::vector<int>& index, const MatrixX& block);
  /// Adds `value` to c_i.
  void addLinear(int i, double value);
  /// Adds the row lower <= sum coeff_k x_{index_k} <= upper; returns its row index
  /// (std::invalid_argument when the two vectors differ in size).
  int addRow(const std::vector<int>& index, const std::vector<double>& coeff, double lower, double upper);
  /// Sets lower <= x_i <= upper (replacing earlier bounds of x_i).
  void setBounds(int i, double lower, double upper);
  /// The assembled problem; the builder stays usable.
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
  kAlglibSparseIpm,  ///< ALGLIB minqp sparse interior point
  kAlglibDenseIpm,   ///< ALGLIB minqp dense interior point
  kAlglibDenseAul,   ///< ALGLIB minqp dense augmented Lagrangian (bounded problems only)
  kMrnavIpm,         ///< project-owned sparse Mehrotra predictor-corrector interior point (default)
};
[[nodiscard]] const char* toString(Backend b);
[[nodiscard]] bool parseEnum(const std::string& text, Backend& b);

struct SolverSettings {
  /// Backend; kMrnavIpm is the fastest on the RLSS trajectory QP (docs/qp.md).
  Backend backend{Backend::kMrnavIpm};
  /// Stopping tolerance on scaled primal/dual residuals and gap, > 0 (ALGLIB's eps; relative
  /// residual tolerance of kMrnavIpm, see docs/qp.md).
  double tolerance{1e-7};
  /// Iteration cap, >= 0, 0 = backend default (kMrnavIpm: 100; ALGLIB AUL: outer iterations,
  /// default 20; ALGLIB IPMs have no cap and ignore it).
  int max_iterations{0};
  /// Accepted residual violation of a returned kOptimal solution [constraint units], > 0.
  double feasibility_tolerance{1e-6};

  /// Field list for strict YAML loading (common/core/config.hpp).
  template <class V>
  void visitFields(V& v) {
    v("backend", backend, "QP backend: mrnav_ipm, alglib_sparse_ipm, alglib_dense_ipm, alglib_dense_aul");
    v("tolerance", tolerance, "stopping tolerance on scaled residuals and gap, > 0");
    v("max_iterations", max_iterations, "iteration cap, >= 0, 0 = backend default");
    v("feasibility_tolerance", feasibility_tolerance, "accepted violation of a solution, > 0");
  }
  /// Reports non-finite or non-positive tolerances and a negative iteration cap.
  void validate(core::Violations& out, const std::string& path) const;
};

/// A QP solver (non-virtual public interface, Drake NVI): `solve` validates the problem, times
/// the call, computes the violation and never throws for solver-side failures. `solve` keeps no
/// state between calls, so one Solver may be used from several threads at once.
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

/// Creates the backend named in `settings`; throws std::invalid_argument for a non-positive
/// tolerance or feasibility_tolerance or a negative max_iterations.
[[nodiscard]] std::unique_ptr<Solver> makeSolver(const SolverSettings& settings = SolverSettings());

}  // namespace mrnav::qp
