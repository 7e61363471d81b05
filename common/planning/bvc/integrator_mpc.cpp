#include "planning/bvc/integrator_mpc.hpp"

#include "planning/teammate_plane_pruning.hpp"
#include "splines/bezier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mrnav::planning::bvc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kAxisName[3] = {"x", "y", "z"};

double factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) {
    f *= i;
  }
  return f;
}

// Variable layout of the sparse MPC QP, one block per step k = 0..M-1: u_k (3 values) followed
// by x_{k+1} (3 axes x order derivatives). x_0 is data, not a variable.
struct Layout {
  int order;
  int steps;
  [[nodiscard]] int block() const { return 3 * (order + 1); }
  [[nodiscard]] int size() const { return steps * block(); }
  [[nodiscard]] int input(int k, int axis) const { return k * block() + axis; }
  [[nodiscard]] int state(int k, int axis, int d) const {
    return (k - 1) * block() + 3 + axis * order + d;
  }
};

void checkProblem(const IntegratorChain& chain, const MpcProblem& p) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("solveMpc: " + what);
  };
  const auto m = static_cast<std::size_t>(p.steps);
  const auto n = static_cast<std::size_t>(chain.order());
  if (p.steps < 1) {
    fail("steps must be >= 1");
  }
  if (p.initial_state.size() != n) {
    fail("initial_state must hold order = " + std::to_string(n) + " derivatives");
  }
  for (const auto& v : p.initial_state) {
    if (!v.allFinite()) {
      fail("initial_state must be finite");
    }
  }
  if (!p.goal.allFinite()) {
    fail("goal must be finite");
  }
  if (p.goal_weights.size() != m || p.input_weights.size() != m) {
    fail("goal_weights and input_weights must hold steps entries");
  }
  for (double w : p.goal_weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) {
      fail("goal_weights must be finite and >= 0");
    }
  }
  for (double w : p.input_weights) {
    if (!(w > 0.0) || !std::isfinite(w)) {
      fail("input_weights must be finite and > 0");
    }
  }
  if (p.derivative_limits.size() != n) {
    fail("derivative_limits must hold order entries");
  }
  for (double l : p.derivative_limits) {
    if (!(l > 0.0)) {
      fail("derivative_limits must be > 0 (+infinity for none)");
    }
  }
  if (!(p.tolerance >= 0.0)) {
    fail("tolerance must be >= 0");
  }
}

/// Slack of the reach boxes [m] beyond the accepted residue (MpcProblem::tolerance on the speed
/// and the position bounds), for the solver's iterate. Safety does not rest on it: the
/// rolled-out solution is checked against every face.
constexpr double kReachMargin = 1e-3;

/// bindingFaces() prunes on the boxes of the instants q, floor(0.7 q), ... only (about 11 of
/// the 80 instants of a 20-step horizon); the other instants reuse the next larger box's faces.
constexpr double kCheckpointRatio = 0.7;

// Describes the first constraint of the MPC that `state` (x_k) violates by more than `tol`.
std::string violation(const MpcProblem& p, const std::vector<Vector3>& state, double tol) {
  std::ostringstream s;
  const Vector3& pos = state[0];
  for (int axis = 0; axis < 3; ++axis) {
    if (pos[axis] < p.position_bounds.min()[axis] - tol ||
        pos[axis] > p.position_bounds.max()[axis] + tol) {
      s << "position " << kAxisName[axis] << " = " << pos[axis] << " outside the workspace ["
        << p.position_bounds.min()[axis] << ", " << p.position_bounds.max()[axis] << "]";
      return s.str();
    }
  }
  for (std::size_t d = 1; d < state.size(); ++d) {
    const double limit = p.derivative_limits[d - 1];
    const double worst = state[d].cwiseAbs().maxCoeff();
    if (worst > limit + tol) {
      s << "derivative " << d << " per-axis magnitude " << worst << " exceeds its bound " << limit;
      return s.str();
    }
  }
  for (std::size_t f = 0; f < p.cell.size(); ++f) {
    const double d = p.cell[f].signedDistance(pos);
    if (d > tol) {
      s << "position outside cell face " << f << " by " << d << " m";
      return s.str();
    }
  }
  return {};
}

// Describes the first constraint that a control point of `piece` (the exact response over one
// step) or of its derivative curves violates by more than `tol` (continuous_constraints).
std::string curveViolation(const MpcProblem& p, const splines::Bezier& piece, int order,
                           double tol) {
  for (int d = 0; d < order; ++d) {
    const splines::Bezier curve = d == 0 ? piece : piece.derivativeCurve(d);
    for (const Vector3& point : curve.controlPoints()) {
      std::vector<Vector3> probe(static_cast<std::size_t>(d) + 1, Vector3::Zero());
      probe[static_cast<std::size_t>(d)] = point;
      if (d == 0) {
        const std::string bad = violation(p, probe, tol);
        if (!bad.empty()) {
          return "control point: " + bad;
        }
        continue;
      }
      const double limit = p.derivative_limits[static_cast<std::size_t>(d - 1)];
      const double worst = point.cwiseAbs().maxCoeff();
      if (worst > limit + tol) {
        std::ostringstream s;
        s << "derivative " << d << " control point per-axis magnitude " << worst
          << " exceeds its bound " << limit;
        return s.str();
      }
    }
  }
  return {};
}

}  // namespace

std::vector<std::vector<std::size_t>> bindingFaces(const MpcProblem& p, double dt) {
  if (p.steps < 1 || p.derivative_limits.empty() || p.initial_state.empty()) {
    throw std::invalid_argument("bindingFaces: needs steps >= 1, derivative limits and x_0");
  }
  const int last = kFirstStepSamples * p.steps;
  std::vector<std::size_t> all(p.cell.size());
  for (std::size_t f = 0; f < all.size(); ++f) {
    all[f] = f;
  }
  std::vector<std::vector<std::size_t>> out(static_cast<std::size_t>(last) + 1);
  const double speed = p.derivative_limits.front();
  if (!p.skip_unreachable_faces || !std::isfinite(speed) || p.cell.empty()) {
    std::fill(out.begin(), out.end(), all);
    return out;
  }
  const Vector3& p0 = p.initial_state.front();
  const geometry::AlignedBox bounds = p.position_bounds.inflated(p.tolerance + kReachMargin);
  out[0] = all;
  std::vector<geometry::Hyperplane> candidates;
  PlanePruning pruning;
  // Pruned at checkpoints q_0 = last > q_1 > ... > 1 (q_{j+1} = floor(0.7 q_j)); an instant
  // between two checkpoints takes the faces kept at the larger one, whose box contains its own.
  const std::vector<std::size_t>* previous = &all;
  int upper = last;  // out[q] for q in (checkpoint, upper] is still to be filled
  for (int q = last; q >= 1; q = std::min(q - 1, static_cast<int>(kCheckpointRatio * q))) {
    const double t = q * dt / kFirstStepSamples;
    const double reach = (speed + p.tolerance) * t + kReachMargin;
    // The reach box within the bounds (solveMpc checks x_0 first; for an x_0 beyond the
    // bounds, which no solution can satisfy, the plain reach box).
    const geometry::AlignedBox reach_box(p0.array() - reach, p0.array() + reach);
    const Vector3 lo = reach_box.min().cwiseMax(bounds.min());
    const Vector3 hi = reach_box.max().cwiseMin(bounds.max());
    const geometry::AlignedBox region =
        (lo.array() <= hi.array()).all() ? geometry::AlignedBox(lo, hi) : reach_box;
    candidates.clear();
    for (const std::size_t f : *previous) {
      candidates.push_back(p.cell[f]);
    }
    prunePlanes(candidates, region, pruning);
    std::vector<std::size_t>& kept = out[static_cast<std::size_t>(q)];
    kept.clear();
    for (const std::size_t c : pruning.kept) {
      kept.push_back((*previous)[c]);
    }
    for (int r = q + 1; r <= upper; ++r) {
      out[static_cast<std::size_t>(r)] = *previous;
    }
    upper = q - 1;
    previous = &kept;
  }
  return out;
}

IntegratorChain::IntegratorChain(int order, double time_step)
    : order_(order), time_step_(time_step) {
  if (order < 1) {
    throw std::invalid_argument("IntegratorChain: order must be >= 1");
  }
  if (!(time_step > 0.0) || !std::isfinite(time_step)) {
    throw std::invalid_argument("IntegratorChain: time_step must be finite and > 0");
  }
  a_ = MatrixX::Zero(order, order);
  b_ = VectorX::Zero(order);
  for (int r = 0; r < order; ++r) {
    for (int s = r; s < order; ++s) {
      a_(r, s) = std::pow(time_step, s - r) / factorial(s - r);
    }
    b_(r) = std::pow(time_step, order - r) / factorial(order - r);
  }
}

IntegratorChain IntegratorChain::forContinuity(int continuity, double time_step) {
  return IntegratorChain(continuity + 1, time_step);
}

std::vector<Vector3> IntegratorChain::step(const std::vector<Vector3>& state,
                                           const Vector3& input) const {
  if (state.size() != static_cast<std::size_t>(order_)) {
    throw std::invalid_argument("IntegratorChain::step: state must hold order derivatives");
  }
  std::vector<Vector3> next(state.size(), Vector3::Zero());
  for (int r = 0; r < order_; ++r) {
    Vector3 value = b_(r) * input;
    for (int s = r; s < order_; ++s) {
      value += a_(r, s) * state[static_cast<std::size_t>(s)];
    }
    next[static_cast<std::size_t>(r)] = value;
  }
  return next;
}

splines::Bezier IntegratorChain::stepCurve(const std::vector<Vector3>& state,
                                           const Vector3& input) const {
  if (state.size() != static_cast<std::size_t>(order_)) {
    throw std::invalid_argument("IntegratorChain::stepCurve: state must hold order derivatives");
  }
  // Taylor coefficients of the ZOH response, scaled to s = t / dt: b_j = x^(j) dt^j / j!, with the
  // held input as the order-th derivative; then monomial -> Bernstein basis.
  const int n = order_;
  Points scaled(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) {
    const Vector3& value = j < n ? state[static_cast<std::size_t>(j)] : input;
    scaled[static_cast<std::size_t>(j)] = value * (std::pow(time_step_, j) / factorial(j));
  }
  Points control(static_cast<std::size_t>(n) + 1, Vector3::Zero());
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= i; ++j) {
      control[static_cast<std::size_t>(i)] +=
          (splines::binomial(i, j) / splines::binomial(n, j)) * scaled[static_cast<std::size_t>(j)];
    }
  }
  return splines::Bezier(std::move(control), time_step_);
}

const char* toString(MpcStatus s) {
  switch (s) {
    case MpcStatus::kSolved:
      return "solved";
    case MpcStatus::kInitialStateInfeasible:
      return "initial_state_infeasible";
    case MpcStatus::kQpFailed:
      return "qp_failed";
    case MpcStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

MpcSolution solveMpc(const IntegratorChain& chain, const MpcProblem& problem,
                     const qp::Solver& solver, const core::StopCondition& stop) {
  checkProblem(chain, problem);
  MpcSolution out;
  const core::Stopwatch build_watch;
  const int n = chain.order();
  const int m = problem.steps;
  const double tol = problem.tolerance;

  // x_0 is fixed, so its constraints (p_0 in V and W, x_0 within bounds; Sec. 4.6.3.1) make the
  // QP infeasible exactly when x_0 violates them; checking them here names the culprit.
  const std::string initial = violation(problem, problem.initial_state, tol);
  if (!initial.empty()) {
    out.status = MpcStatus::kInitialStateInfeasible;
    out.message = "current state infeasible: " + initial;
    return out;
  }

  const Layout layout{n, m};
  qp::ProblemBuilder builder(layout.size());
  // The faces that can bind at the instant q dt / kFirstStepSamples after x_0.
  const std::vector<std::vector<std::size_t>> binding = bindingFaces(problem, chain.timeStep());
  const auto facesAt = [&](int quarter) -> const std::vector<std::size_t>& {
    return binding[static_cast<std::size_t>(quarter)];
  };
  for (int k = 1; k <= m; ++k) {
    const double lambda = problem.goal_weights[static_cast<std::size_t>(k - 1)];
    for (int axis = 0; axis < 3; ++axis) {
      const int i = layout.state(k, axis, 0);
      builder.addHessian(i, i, 2.0 * lambda);
      builder.addLinear(i, -2.0 * lambda * problem.goal[axis]);
      builder.setBounds(i, problem.position_bounds.min()[axis],
                        problem.position_bounds.max()[axis]);
      for (int d = 1; d < n; ++d) {
        const double limit = problem.derivative_limits[static_cast<std::size_t>(d - 1)];
        builder.setBounds(layout.state(k, axis, d), -limit, limit);
      }
    }
  }
  const double input_limit = problem.derivative_limits[static_cast<std::size_t>(n - 1)];
  for (int k = 0; k < m; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const int i = layout.input(k, axis);
      builder.addHessian(i, i, 2.0 * problem.input_weights[static_cast<std::size_t>(k)]);
      builder.setBounds(i, -input_limit, input_limit);
    }
  }

  const MatrixX& a = chain.a();
  const VectorX& b = chain.b();
  std::vector<int> index;
  std::vector<double> coeff;
  for (int k = 0; k < m; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int d = 0; d < n; ++d) {
        index.assign({layout.state(k + 1, axis, d), layout.input(k, axis)});
        coeff.assign({1.0, -b(d)});
        double rhs = 0.0;
        for (int s = d; s < n; ++s) {
          if (k == 0) {
            rhs += a(d, s) * problem.initial_state[static_cast<std::size_t>(s)][axis];
          } else {
            index.push_back(layout.state(k, axis, s));
            coeff.push_back(-a(d, s));
          }
        }
        builder.addRow(index, coeff, rhs, rhs);
      }
    }
  }
  for (int k = 1; k <= m; ++k) {
    for (const std::size_t f : facesAt(kFirstStepSamples * k)) {
      const geometry::Hyperplane& face = problem.cell[f];
      index.assign({layout.state(k, 0, 0), layout.state(k, 1, 0), layout.state(k, 2, 0)});
      coeff.assign({face.normal().x(), face.normal().y(), face.normal().z()});
      builder.addRow(index, coeff, -kInf, -face.offset());
    }
  }
  if (problem.continuous_constraints) {
    // Control point r of derivative d over step k (degree q = n - d): with the scaled Taylor
    // coefficients b_i = x_{d+i} dt^i / i! (x_n = u_k), P_r = sum_{i<=r} C(r,i)/C(q,i) b_i.
    // The end points are the step states, already constrained; the inner ones get rows. They
    // never involve u_k (i <= q - 1), so those of the first step are fixed by x_0 and get none.
    const double dt = chain.timeStep();
    std::vector<double> weight;
    for (int k = 1; k < m; ++k) {
      for (int d = 0; d < n; ++d) {
        const int q = n - d;
        const double limit =
            d == 0 ? kInf : problem.derivative_limits[static_cast<std::size_t>(d - 1)];
        if (d > 0 && !std::isfinite(limit)) {
          continue;
        }
        for (int r = 1; r < q; ++r) {
          weight.assign(static_cast<std::size_t>(r) + 1, 0.0);
          for (int i = 0; i <= r; ++i) {
            weight[static_cast<std::size_t>(i)] =
                splines::binomial(r, i) / splines::binomial(q, i) * std::pow(dt, i) / factorial(i);
          }
          // One axis of P_r as (indices, coefficients, constant from the fixed x_0).
          const auto axisTerms = [&](int axis, double scale, std::vector<int>& idx,
                                     std::vector<double>& cf) {
            for (int i = 0; i <= r; ++i) {
              const int j = d + i;
              const double w = scale * weight[static_cast<std::size_t>(i)];
              if (j == n) {
                idx.push_back(layout.input(k, axis));
                cf.push_back(w);
              } else {
                idx.push_back(layout.state(k, axis, j));
                cf.push_back(w);
              }
            }
          };
          if (d == 0) {
            for (const std::size_t f : facesAt(kFirstStepSamples * (k + 1))) {
              const geometry::Hyperplane& face = problem.cell[f];
              index.clear();
              coeff.clear();
              for (int axis = 0; axis < 3; ++axis) {
                axisTerms(axis, face.normal()[axis], index, coeff);
              }
              builder.addRow(index, coeff, -kInf, -face.offset());
            }
          }
          for (int axis = 0; axis < 3; ++axis) {
            index.clear();
            coeff.clear();
            axisTerms(axis, 1.0, index, coeff);
            const double lo = d == 0 ? problem.position_bounds.min()[axis] : -limit;
            const double hi = d == 0 ? problem.position_bounds.max()[axis] : limit;
            builder.addRow(index, coeff, lo, hi);
          }
        }
      }
    }
  }
  if (problem.continuous_constraints) {
    // The first step's inner control points are fixed by x_0; its curve is constrained at
    // kFirstStepSamples - 1 inner instants instead, where it is linear in u_0:
    // x^(d)(t) = sum_{i < n-d} x_{d+i} t^i / i! + u_0 t^(n-d) / (n-d)!.
    for (int j = 1; j < kFirstStepSamples; ++j) {
      const double t = chain.timeStep() * j / kFirstStepSamples;
      for (int d = 0; d < n; ++d) {
        const double limit =
            d == 0 ? kInf : problem.derivative_limits[static_cast<std::size_t>(d - 1)];
        if (d > 0 && !std::isfinite(limit)) {
          continue;
        }
        const double w_input = std::pow(t, n - d) / factorial(n - d);
        Vector3 fixed = Vector3::Zero();
        for (int i = 0; d + i < n; ++i) {
          fixed += problem.initial_state[static_cast<std::size_t>(d + i)] *
                   (std::pow(t, i) / factorial(i));
        }
        if (d == 0) {
          for (const std::size_t f : facesAt(j)) {
            const geometry::Hyperplane& face = problem.cell[f];
            index.assign({layout.input(0, 0), layout.input(0, 1), layout.input(0, 2)});
            coeff.assign({w_input * face.normal().x(), w_input * face.normal().y(),
                          w_input * face.normal().z()});
            builder.addRow(index, coeff, -kInf, -face.offset() - face.normal().dot(fixed));
          }
        }
        for (int axis = 0; axis < 3; ++axis) {
          const double lo = d == 0 ? problem.position_bounds.min()[axis] : -limit;
          const double hi = d == 0 ? problem.position_bounds.max()[axis] : limit;
          index.assign({layout.input(0, axis)});
          coeff.assign({w_input});
          builder.addRow(index, coeff, lo - fixed[axis], hi - fixed[axis]);
        }
      }
    }
  }
  const qp::Problem qp_problem = builder.build();
  out.num_variables = qp_problem.numVariables();
  out.num_constraints = qp_problem.numConstraints();
  out.build_seconds = build_watch.elapsedS();

  if (stop.stopRequested()) {
    out.status = MpcStatus::kTimeLimit;
    out.message = "stop requested before the QP solve";
    return out;
  }
  out.qp = solver.solve(qp_problem, stop);
  if (out.qp.status != qp::Status::kOptimal) {
    out.status =
        out.qp.status == qp::Status::kTimeLimit ? MpcStatus::kTimeLimit : MpcStatus::kQpFailed;
    out.message = std::string("qp ") + qp::toString(out.qp.status) +
                  (out.qp.message.empty() ? std::string() : ": " + out.qp.message);
    return out;
  }

  // Roll the dynamics out from x_0 with the optimal inputs so that the returned states and curve
  // satisfy x_{k+1} = A x_k + B u_k exactly; the solver's equality residue only moves them
  // slightly, which the check below bounds.
  out.inputs.resize(static_cast<std::size_t>(m));
  out.states.reserve(static_cast<std::size_t>(m) + 1);
  out.states.push_back(problem.initial_state);
  std::vector<splines::Bezier> pieces;
  pieces.reserve(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    Vector3 u;
    for (int axis = 0; axis < 3; ++axis) {
      u[axis] = std::clamp(out.qp.solution[layout.input(k, axis)], -input_limit, input_limit);
    }
    out.inputs[static_cast<std::size_t>(k)] = u;
    pieces.push_back(chain.stepCurve(out.states.back(), u));
    out.states.push_back(chain.step(out.states.back(), u));
    std::string bad = violation(problem, out.states.back(), tol);
    if (bad.empty() && problem.continuous_constraints && k > 0) {
      bad = curveViolation(problem, pieces.back(), n, tol);
    }
    if (!bad.empty()) {
      out.status = MpcStatus::kQpFailed;
      out.message =
          "qp solution violates a constraint at step " + std::to_string(k + 1) + ": " + bad;
      out.inputs.clear();
      out.states.clear();
      return out;
    }
  }
  out.trajectory = splines::PiecewiseBezier(std::move(pieces));
  out.status = MpcStatus::kSolved;
  return out;
}

void toPlanResult(MpcSolution solution, const std::string& detail, PlanResult& result) {
  result.stages.push_back({"qp_build", solution.build_seconds});
  result.stages.push_back({"qp_solve", solution.qp.solve_time_s});
  switch (solution.status) {
    case MpcStatus::kSolved:
      result.status = PlanStatus::kSuccess;
      result.trajectory = std::move(solution.trajectory);
      result.message = detail;
      break;
    case MpcStatus::kTimeLimit:
      result.status = PlanStatus::kTimeLimit;
      result.message = solution.message;
      break;
    case MpcStatus::kInitialStateInfeasible:
    case MpcStatus::kQpFailed:
      result.status = PlanStatus::kOptimizationFailed;
      result.message = solution.message + " (" + detail + ")";
      break;
  }
}

}  // namespace mrnav::planning::bvc
