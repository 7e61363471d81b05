#include "qp/backends.hpp"

#include <optimization.h>

#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

namespace mrnav::qp::detail {

namespace {

using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Penalty coefficient of DENSE-AUL (ALGLIB recommends 100..10000); the largest keeps the
// constraint violation of the outer iterations smallest.
constexpr double kAulPenalty = 1e4;
// Outer iterations of DENSE-AUL when SolverSettings::max_iterations is 0.
constexpr int kAulOuterIterations = 20;
// DENSE-AUL violation [constraint units] above which the constraints are reported inconsistent.
constexpr double kAulInfeasibleViolation = 1e-3;

// Copies the non-zeros of `m` (selected by `keep(row, col)`) into an ALGLIB CRS matrix.
template <typename Keep>
void toAlglibCrs(const RowMajorMatrix& m, Keep keep, alglib::sparsematrix& out) {
  const auto rows = static_cast<alglib::ae_int_t>(m.rows());
  alglib::integer_1d_array ner;
  ner.setlength(rows);
  for (int r = 0; r < m.outerSize(); ++r) {
    alglib::ae_int_t count = 0;
    for (RowMajorMatrix::InnerIterator it(m, r); it; ++it) {
      if (it.value() != 0.0 && keep(r, it.col())) {
        ++count;
      }
    }
    ner[r] = count;
  }
  alglib::sparsecreatecrs(rows, static_cast<alglib::ae_int_t>(m.cols()), ner, out);
  for (int r = 0; r < m.outerSize(); ++r) {
    for (RowMajorMatrix::InnerIterator it(m, r); it; ++it) {
      if (it.value() != 0.0 && keep(r, it.col())) {
        alglib::sparseset(out, r, it.col(), it.value());
      }
    }
  }
}

alglib::real_1d_array toAlglib(const VectorX& v) {
  alglib::real_1d_array a;
  a.setcontent(static_cast<alglib::ae_int_t>(v.size()), v.data());
  return a;
}

// Maps minqpresults' Rep.TerminationType (documented in ALGLIB 3.19 optimization.h:
// -9 scale failure, -5 wrong solver, -4 unbounded, -3 inconsistent constraints, -2 IPM could
// not find a primal/dual feasible point, >0 success, 7 stopping conditions too stringent).
Status mapTermination(alglib::ae_int_t code, std::string& detail) {
  switch (code) {
    case -4:
      detail = "ALGLIB: objective unbounded below under the constraints (-4)";
      return Status::kUnbounded;
    case -3:
      detail = "ALGLIB: inconsistent constraints (-3)";
      return Status::kInfeasible;
    case -2:
      detail = "ALGLIB IPM: no primal/dual feasible point found, infeasible or unbounded (-2)";
      return Status::kInfeasible;
    case 5:
      detail = "ALGLIB: iteration limit (5)";
      return Status::kIterationLimit;
    case 7:
      // Further progress impossible at machine precision; the point is accepted when the
      // feasibility check in Solver::solve passes.
      detail = "ALGLIB: stopping conditions too stringent, best point returned (7)";
      return Status::kOptimal;
    default:
      break;
  }
  std::ostringstream out;
  out << "ALGLIB termination type " << code;
  detail = out.str();
  return code > 0 ? Status::kOptimal : Status::kNumericalFailure;
}

class AlglibSolver final : public Solver {
 public:
  explicit AlglibSolver(const SolverSettings& settings) : Solver(settings) {}

 private:
  Result doSolve(const Problem& problem, const core::StopCondition& stop) const override {
    Result result;
    if (stop.stopRequested()) {
      // ALGLIB minqp offers no termination request, so the stop condition is honoured only
      // before the solve starts.
      result.status = Status::kTimeLimit;
      result.message = "stop requested before the ALGLIB solve started";
      return result;
    }
    try {
      solveWithAlglib(problem, result);
    } catch (const alglib::ap_error& e) {
      result = Result();
      result.status = Status::kNumericalFailure;
      result.message = "ALGLIB error: " + e.msg;
    } catch (const std::exception& e) {
      result = Result();
      result.status = Status::kNumericalFailure;
      result.message = std::string("ALGLIB backend: ") + e.what();
    } catch (...) {
      result = Result();
      result.status = Status::kNumericalFailure;
      result.message = "ALGLIB backend: unknown exception";
    }
    return result;
  }

  void solveWithAlglib(const Problem& problem, Result& result) const {
    const int n = problem.numVariables();
    const int m = problem.numConstraints();
    alglib::minqpstate state;
    alglib::minqpcreate(n, state);
    alglib::minqpsetlinearterm(state, toAlglib(problem.linear));

    const RowMajorMatrix hessian = problem.hessian;
    bool positive_diagonal = true;
    VectorX scale = VectorX::Ones(n);
    for (int i = 0; i < n; ++i) {
      const double d = hessian.coeff(i, i);
      if (d > 0.0) {
        scale[i] = 1.0 / std::sqrt(d);
      } else {
        positive_diagonal = false;
      }
    }
    if (hessian.nonZeros() > 0) {
      alglib::sparsematrix h;
      toAlglibCrs(hessian, [](int r, int c) { return c <= r; }, h);
      alglib::minqpsetquadratictermsparse(state, h, false);
    }
    if (positive_diagonal) {
      alglib::minqpsetscaleautodiag(state);
    } else {
      // minqpsetscaleautodiag fails (-9) on a non-positive diagonal: same rule, 1 where undefined.
      alglib::minqpsetscale(state, toAlglib(scale));
    }

    alglib::minqpsetbc(state, toAlglib(problem.var_lower), toAlglib(problem.var_upper));
    if (m > 0) {
      const RowMajorMatrix a = problem.constraints;
      alglib::sparsematrix sa;
      toAlglibCrs(a, [](int, int) { return true; }, sa);
      alglib::minqpsetlc2(state, sa, toAlglib(problem.lower), toAlglib(problem.upper), m);
    }

    const SolverSettings& s = settings();
    switch (s.backend) {
      case Backend::kAlglibDenseIpm:
        alglib::minqpsetalgodenseipm(state, s.tolerance);
        break;
      case Backend::kAlglibDenseAul:
        alglib::minqpsetalgodenseaul(state, s.tolerance, kAulPenalty,
                                     s.max_iterations > 0 ? s.max_iterations : kAulOuterIterations);
        break;
      case Backend::kAlglibSparseIpm:
      case Backend::kMrnavIpm:  // not routed here by makeSolver
        alglib::minqpsetalgosparseipm(state, s.tolerance);
        break;
    }
    alglib::minqpoptimize(state);

    alglib::real_1d_array x;
    alglib::minqpreport rep;
    alglib::minqpresults(state, x, rep);
    result.status = mapTermination(rep.terminationtype, result.message);
    result.iterations = static_cast<int>(rep.inneriterationscount + rep.outeriterationscount);
    if (x.length() == n) {
      result.solution = Eigen::Map<const VectorX>(x.getcontent(), n);
    }
    if (s.backend == Backend::kAlglibDenseAul && result.status == Status::kOptimal &&
        result.solution.size() == n) {
      // DENSE-AUL reports success at the least-violation point of inconsistent constraints;
      // a violation this far above any tolerance is reported as detected infeasibility.
      const double violation = problem.maxViolation(result.solution);
      if (violation > kAulInfeasibleViolation) {
        std::ostringstream out;
        out << "; DENSE-AUL point violates constraints by " << violation << ": constraints look inconsistent";
        result.status = Status::kInfeasible;
        result.message += out.str();
      }
    }
  }
};

}  // namespace

std::unique_ptr<Solver> makeAlglibSolver(const SolverSettings& settings) {
  return std::make_unique<AlglibSolver>(settings);
}

}  // namespace mrnav::qp::detail
