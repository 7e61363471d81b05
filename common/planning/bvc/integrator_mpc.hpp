#pragma once
/// The BVC-family model predictive controller (Sec. 4.6.3.1, Sec. 5.6.1): a discrete linear
/// time-invariant system with position output, x_{k+1} = A x_k + B u_k, p_k = C x_k, optimised
/// as one convex QP over M steps with the positions constrained to a convex cell.

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "planning/planner.hpp"
#include "qp/qp.hpp"
#include "splines/piecewise_bezier.hpp"

#include <string>
#include <vector>

namespace mrnav::planning::bvc {

/// Per-axis chain of `order()` integrators discretised exactly with a zero-order-hold input
/// (Sec. 4.6.3.3: a double integrator for velocity continuity, a triple integrator for
/// acceleration continuity). The state holds the derivatives 0..order-1 of position, the input is
/// the order-th derivative, C selects the position (D = 0). Throws std::invalid_argument when
/// order < 1 or time_step is not > 0.
class IntegratorChain {
 public:
  IntegratorChain(int order, double time_step);
  /// The chain whose state is continuous up to derivative `continuity` (order continuity + 1).
  [[nodiscard]] static IntegratorChain forContinuity(int continuity, double time_step);

  [[nodiscard]] int order() const { return order_; }
  [[nodiscard]] double timeStep() const { return time_step_; }
  /// order x order: A(r, s) = dt^(s-r) / (s-r)! for s >= r.
  [[nodiscard]] const MatrixX& a() const { return a_; }
  /// order: B(r) = dt^(order-r) / (order-r)!.
  [[nodiscard]] const VectorX& b() const { return b_; }

  /// x_{k+1} of all three axes; `state` holds derivatives 0..order-1 (size checked, throws).
  [[nodiscard]] std::vector<Vector3> step(const std::vector<Vector3>& state,
                                          const Vector3& input) const;
  /// The exact continuous-time response over one step from `state` under the held `input`: a
  /// Bezier of degree order() and duration timeStep() (throws like step()).
  [[nodiscard]] splines::Bezier stepCurve(const std::vector<Vector3>& state,
                                          const Vector3& input) const;

 private:
  int order_;
  double time_step_;
  MatrixX a_;
  VectorX b_;
};

/// One MPC query: minimise sum_{k=1..M} lambda_k |p_k - goal|^2 + sum_{k=0..M-1} theta_k |u_k|^2
/// subject to the dynamics, p_k in `cell` and in `position_bounds` for k = 0..M, and the per-axis
/// derivative and input bounds (the eBVC problem of Sec. 4.6.3.1).
struct MpcProblem {
  int steps{50};                           ///< M >= 1
  std::vector<Vector3> initial_state;      ///< x_0: derivatives 0..order-1 of position
  Vector3 goal{Vector3::Zero()};           ///< position the cost pulls every p_k to [m]
  std::vector<double> goal_weights;        ///< lambda_1..lambda_M (size M, >= 0)
  std::vector<double> input_weights;       ///< theta_0..theta_{M-1} (size M, > 0)
  std::vector<geometry::Hyperplane> cell;  ///< faces n.p + a <= 0 on the position
  /// Box the positions stay in (the workspace already shrunk by the robot shape) [m].
  geometry::AlignedBox position_bounds{Vector3::Constant(-1e3), Vector3::Constant(1e3)};
  /// Per-axis bound on |p^(d)| for d = 1..order; entry order-1 bounds the input; +infinity for
  /// none (size order, each > 0) [m/s^d].
  std::vector<double> derivative_limits;
  /// Violation of a constraint by the fixed x_0 or by the rolled-out solution that is still
  /// accepted (solver and round-off residue) [m, m/s^d].
  double tolerance{1e-5};
  /// Also constrain the Bezier control points of every step's exact response (positions in the
  /// cell and bounds, derivatives 1..order-1 within their limits), so that by the convex hull
  /// property every constraint holds at every instant of the trajectory after the first step;
  /// the first step's inner control points are fixed by x_0, so its curve is constrained at the
  /// instants dt/4, dt/2 and 3 dt/4 instead. false: at the step instants only, as the text's
  /// discrete-time MPC (Sec. 4.6.3.1).
  bool continuous_constraints{false};
  /// Leave out the cell rows that cannot bind (bindingFaces()): with the per-axis speed bound v,
  /// p(t) stays in the box x_0 +- v t, and a face that holds on the whole box, or that a kept
  /// face implies there, is redundant at t. The optimum is unchanged; the QP shrinks when the
  /// cell has many far or near-parallel faces (AsyncBVC's hyperplane trajectories).
  bool skip_unreachable_faces{false};
};

enum class MpcStatus {
  kSolved,                  ///< optimal; the rolled-out states meet every constraint
  kInitialStateInfeasible,  ///< x_0 violates the cell, the bounds or the limits (QP infeasible)
  kQpFailed,                ///< the solver reported infeasible, unbounded or a failure
  kTimeLimit,               ///< the stop condition fired
};
[[nodiscard]] const char* toString(MpcStatus s);

struct MpcSolution {
  MpcStatus status{MpcStatus::kQpFailed};
  std::string message;                       ///< detail when not solved
  std::vector<Vector3> inputs;               ///< u_0..u_{M-1} (when solved)
  std::vector<std::vector<Vector3>> states;  ///< x_0..x_M rolled out from x_0 with `inputs`
  /// One Bezier of degree order() per step: the exact ZOH response, C^(order-1) at the joints.
  splines::PiecewiseBezier trajectory;
  qp::Result qp;  ///< solver diagnostics
  int num_variables{0};
  int num_constraints{0};
  double build_seconds{0.0};  ///< QP assembly wall time
};

/// The first step's curve is constrained at the instants j dt / kFirstStepSamples, j = 1..3
/// (MpcProblem::continuous_constraints).
inline constexpr int kFirstStepSamples = 4;

/// The cell faces that can bind at every instant q dt / kFirstStepSamples, q = 0..M
/// kFirstStepSamples, after x_0 (entry q: indices into problem.cell, ascending). With
/// skip_unreachable_faces (not in the text) and a finite per-axis speed bound v, a position
/// at time t lies in the box x_0 +- v t within the position bounds; on that box (grown by the
/// tolerance and 1 mm) prunePlanes() (planning/teammate_plane_pruning.hpp) drops every face
/// that holds on the whole box or is implied there by a kept face, so every point of the box
/// that satisfies the kept faces satisfies them all: the QP's feasible set and optimum are
/// unchanged (docs/ebvc.md "BVC and AsyncBVC"). Entry 0 and every entry without the option:
/// all faces. The boxes are nested, so the faces kept at q are pruned again at q - 1. Throws
/// std::invalid_argument without steps, derivative limits or x_0.
[[nodiscard]] std::vector<std::vector<std::size_t>> bindingFaces(const MpcProblem& problem,
                                                                 double time_step);

/// Builds and solves the MPC QP (sparse form: states and inputs are both variables, the
/// dynamics are equality rows). Throws std::invalid_argument when the problem's sizes or values
/// are inconsistent with `chain`; solver failures are statuses.
[[nodiscard]] MpcSolution solveMpc(const IntegratorChain& chain, const MpcProblem& problem,
                                   const qp::Solver& solver,
                                   const core::StopCondition& stop = core::StopCondition());

/// The planner's result for a solved (or failed) MPC: stage timings qp_build and qp_solve
/// appended, status kSuccess / kTimeLimit / kOptimizationFailed, the trajectory on success, and
/// `detail` (sizes of the problem) in the message.
void toPlanResult(MpcSolution solution, const std::string& detail, PlanResult& result);

}  // namespace mrnav::planning::bvc
