#pragma once
/// BVC (Sec. 5.6.1) and AsyncBVC (Sec. 5.6.2): the buffered Voronoi cell MPC of Zhou et al.
/// [135] on the linear dynamics of Sec. 4.6.3.1, synchronous (Voronoi cell of the sensed
/// robots) or asynchronous (the teammates' Voronoi hyperplane trajectories, Snapshot::
/// teammate_constraints). Obstacle-free, as in the text. Reference: docs/ebvc.md "BVC and
/// AsyncBVC".

#include "core/config.hpp"
#include "planning/bvc/buffered_voronoi.hpp"
#include "planning/bvc/integrator_mpc.hpp"
#include "planning/planner.hpp"
#include "planning/stall_detector.hpp"
#include "qp/qp.hpp"

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrnav::planning::bvc {

/// Parameters of BVC and AsyncBVC with the values of Sec. 5.6.3 (l. 4051-4066) as defaults. The
/// dynamics are the chain of continuity + 1 integrators with position output (the text: double
/// integrator, i.e. robots.continuity 1).
struct BvcConfig {
  /// Number of MPC steps M, in [1, 10000] (Sec. 5.6.3: 20).
  int horizon_steps{20};
  /// Discretisation time step [s], > 0 (Sec. 5.6.3: 0.2 s, so 4 s long plans).
  double time_step{0.2};
  /// lambda_k, weight of |p_k - g_i|^2 for every k = 1..M, >= 0 (Sec. 5.6.3: 2).
  double goal_weight{2.0};
  /// theta_k, weight of |u_k|^2 for every k, > 0 (Sec. 5.6.3: 1).
  double input_weight{1.0};
  /// Per-axis bounds on |p^(k)| for k = 1, 2, ... (entry k-1; the last chain derivative is the
  /// input) [m/s^k], each > 0 (Sec. 5.6.3: 2 m/s, 5 m/s^2). The planner uses
  /// min(bound, gamma_k / sqrt 3) so that the task's norm limits gamma_k hold too; derivatives
  /// beyond the list are bounded by gamma_k / sqrt 3 only (none without gamma_k).
  std::vector<double> axis_limits{2.0, 5.0};
  /// Sphere radius r of every robot [m] (Sec. 5.6.3: 0.4 m, the 0.27 m robot plus a tracking
  /// buffer), in [0, 100]; 0 = the enclosing sphere of the task shape for the ego robot and of
  /// each sensed shape for teammates (Sec. 4.6.3.3). A positive r must contain the task shape.
  double robot_radius{0.0};
  /// Right-hand rule (the deadlock resolution of BVC [135], not in Sec. 5.6.1) [m], in
  /// [0, 100]: the goal of the cost moves sideways, to the right of the horizontal direction
  /// from the robot to g_i, by min(right_hand_offset, half that distance), so a symmetric jam
  /// turns into a roundabout. 0 = the text's goal g_i.
  double right_hand_offset{0.0};
  /// Stall climb (not in the text; docs/ebvc.md "Stall climb") [m], in [0, 100]: while the robot
  /// is stalled horizontally (StallDetector on the horizontal projections: every call of the
  /// last stall_window seconds within stall_distance of its position, short of g_i) and for
  /// stall_window seconds after, the goal
  /// of the cost moves up by stall_climb for even robot ids and down for odd ones, so that a
  /// standoff of robots at one height, which the right-hand rule does not break, opens
  /// vertically. The constraints are unchanged, so safety is too. 0 = off (the text).
  double stall_climb{0.0};
  /// Window of the stall test [s], > 0.
  double stall_window{5.0};
  /// Radius of the stall test [m], > 0.
  double stall_distance{0.1};
  /// When the current position is already inside the buffer of a robot-robot plane, shrink that
  /// plane's buffer to the current clearance, but never below the enclosing radius of the task
  /// shape (the true robot): the true shapes stay on their sides of the shared plane, only the
  /// tracking margin r - r_true is given up (docs/ebvc.md "BVC and AsyncBVC"). Not in the text;
  /// false: such a state is start-infeasible (Sec. 5.6.4).
  bool relax_violated_buffers{false};
  /// Constrain every step's Bezier control points as well as the step states, so that the
  /// robot-robot planes, the workspace and the per-axis limits hold at every instant (the
  /// kinematic lab executes plans exactly); false = at the step instants only, as the text's
  /// discrete-time MPC.
  bool continuous_constraints{true};
  /// With continuous_constraints, leave out the face rows that cannot bind at an instant: the
  /// faces that hold on the instant's reach box, or that a kept face implies there
  /// (bindingFaces(), not in the text; exact: the optimum does not change). false = every face
  /// at every instant.
  bool prune_faces{true};
  /// Accepted violation of a constraint by the current state and by the rolled-out MPC solution
  /// (solver residue) [m, m/s^k], in [0, 1e-2].
  double constraint_tolerance{1e-5};
  qp::SolverSettings qp;  ///< MPC solver

  template <class V>
  void visitFields(V& v) {
    v("horizon_steps", horizon_steps, "MPC steps M, in [1, 10000] (Sec. 5.6.3: 20)");
    v("time_step", time_step, "discretisation step [s], > 0 (Sec. 5.6.3: 0.2)");
    v("goal_weight", goal_weight, "lambda_k, weight of |p_k - goal|^2, >= 0 (2)");
    v("input_weight", input_weight, "theta_k, weight of |u_k|^2, > 0 (1)");
    v("axis_limits", axis_limits,
      "per-axis bounds on velocity, acceleration, ... [m/s^k], each > 0 (2, 5)");
    v("robot_radius", robot_radius,
      "sphere radius of every robot [m], in [0, 100]; 0 = enclosing spheres (Sec. 5.6.3: 0.4)");
    v("right_hand_offset", right_hand_offset,
      "sideways goal offset to the right [m], in [0, 100]; 0 = the text's goal");
    v("stall_climb", stall_climb,
      "vertical goal offset while stalled [m], up for even ids, down for odd, in [0, 100]; 0 = off");
    v("stall_window", stall_window, "window of the stall test [s], > 0 (5)");
    v("stall_distance", stall_distance, "radius of the stall test [m], > 0 (0.1)");
    v("relax_violated_buffers", relax_violated_buffers,
      "shrink a violated plane buffer down to the true shape's radius (not in the text)");
    v("continuous_constraints", continuous_constraints,
      "constraints hold between the steps too (control points); false = at the steps only");
    v("prune_faces", prune_faces,
      "drop face rows that cannot bind on the reach box of their instant (exact; not in the text)");
    v("constraint_tolerance", constraint_tolerance,
      "accepted constraint residue [m, m/s^k], in [0, 1e-2]");
    v("qp", qp, "MPC solver");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Where the robot-robot constraints of the MPC come from.
enum class TeammateSource {
  /// BVC (Sec. 5.6.1): the buffered Voronoi cell of the robots sensed now (Snapshot::robots).
  kVoronoiCell,
  /// AsyncBVC (Sec. 5.6.2): every hyperplane of Snapshot::teammate_constraints (the teammates'
  /// active Voronoi hyperplane trajectories), buffered by the robot radius.
  kTeammateConstraints,
};

/// BVC behind the common Planner interface: minimise sum_k lambda |p_k - g_i|^2 + theta |u_k|^2
/// over M steps of the integrator chain, every position p_1..p_M constrained so that the robot's
/// sphere stays in its half-space of every robot-robot plane, positions in the workspace shrunk
/// by the sphere, per-axis state and input bounds (Sec. 5.6.1). g_i is the end of the desired
/// trajectory. Static obstacles are ignored (the text's environment is obstacle-free). When the
/// current position already violates a robot-robot constraint (Sec. 5.6.4, Fig. 5.5) the call
/// fails with PlanResult::start_infeasible. Throws core::ConfigError for an invalid config and
/// std::invalid_argument when the sphere does not fit the workspace or does not contain the
/// task shape.
class BvcPlanner : public Planner {
 public:
  BvcPlanner(RobotTask task, BvcConfig config,
             TeammateSource source = TeammateSource::kVoronoiCell);
  ~BvcPlanner() override;
  [[nodiscard]] const char* name() const override;
  [[nodiscard]] const BvcConfig& config() const { return config_; }
  [[nodiscard]] TeammateSource source() const { return source_; }

 private:
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;
  /// The robot-robot faces on the position p (n.p + a <= 0).
  [[nodiscard]] std::optional<std::vector<geometry::Hyperplane>> faces(
      const Snapshot& snapshot) const;

  BvcConfig config_;
  TeammateSource source_;
  IntegratorChain chain_;
  Sphere sphere_;  // the ego sphere at the origin (centre = shape centre offset)
  double true_radius_;  // enclosing radius of the task shape
  geometry::AlignedBox position_bounds_;
  std::vector<double> derivative_limits_;
  std::unique_ptr<qp::Solver> solver_;
  StallDetector stall_;
  /// The stall climb is on until this time [s].
  double climb_until_{-std::numeric_limits<double>::infinity()};
  double last_time_{-std::numeric_limits<double>::infinity()};
};

/// AsyncBVC (Sec. 5.6.2): BvcPlanner with TeammateSource::kTeammateConstraints.
class AsyncBvcPlanner final : public BvcPlanner {
 public:
  AsyncBvcPlanner(RobotTask task, BvcConfig config)
      : BvcPlanner(std::move(task), std::move(config), TeammateSource::kTeammateConstraints) {}
};

}  // namespace mrnav::planning::bvc
