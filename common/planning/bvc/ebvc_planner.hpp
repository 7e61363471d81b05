#pragma once
/// eBVC: the extended buffered Voronoi cell MPC baseline of Sec. 4.6.3.1.

#include "core/config.hpp"
#include "planning/bvc/buffered_voronoi.hpp"
#include "planning/bvc/integrator_mpc.hpp"
#include "planning/planner.hpp"
#include "qp/qp.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrnav::planning::bvc {

/// Parameters of the eBVC baseline (Sec. 4.6.3.1) with the dissertation's values as defaults
/// (Sec. 4.6.3.3, l. 3143-3163). The dynamics are not a parameter: the system is the chain of
/// continuity + 1 integrators with position output (l. 3129-3131), its state and input bounds
/// come from the task's maximum derivatives, and the robot sphere from the task's shape.
struct EbvcConfig {
  /// Number of MPC steps M (l. 3143); M * time_step is the planning horizon; >= 1.
  int horizon_steps{50};
  /// Discretisation time step Delta t of the LTI system (l. 3145) [s], > 0.
  double time_step{0.1};
  /// Distance-to-goal weight lambda_1 of the position after the first step (l. 3147), >= 0.
  double first_goal_weight{120.0};
  /// Distance-to-goal weight lambda_i of the positions after steps i >= 2 (l. 3147), >= 0.
  double goal_weight{20.0};
  /// Input magnitude weight theta_i of every step (l. 3149), > 0.
  double input_weight{1.0};
  /// Obstacle check distance o~ (l. 3157): octree leaf boxes whose enclosing sphere is farther
  /// than this from the robot's sphere generate no Voronoi face [m], >= 0.
  double obstacle_check_distance{2.0};
  /// Robot check distance r~ (l. 3157): robots whose enclosing sphere is farther than this from
  /// the robot's sphere generate no Voronoi face [m], >= 0.
  double robot_check_distance{2.0};
  /// The per-axis (box) state and input bounds are this fraction of the task's norm limits
  /// gamma_k; 1/sqrt(3) inscribes the box in the norm ball so that the bounds "obey the dynamic
  /// limits of the robots" (l. 3145-3147) in 3D; in (0, 1].
  double axis_limit_fraction{1.0 / std::sqrt(3.0)};
  /// Accepted violation of a constraint by the current state and by the rolled-out MPC solution
  /// (solver residue) [m, m/s^k], in [0, 1e-2].
  double constraint_tolerance{1e-5};
  qp::SolverSettings qp;  ///< MPC solver

  template <class V>
  void visitFields(V& v);
  void validate(core::Violations& out, const std::string& path) const;
};

template <class V>
void EbvcConfig::visitFields(V& v) {
  v("horizon_steps", horizon_steps, "MPC steps M, >= 1 (Sec. 4.6.3.3: 50)");
  v("time_step", time_step, "discretisation step Delta t [s], > 0 (Sec. 4.6.3.3: 0.1)");
  v("first_goal_weight", first_goal_weight,
    "lambda_1, weight of |p_1 - d(T + M dt)|^2, >= 0 (120)");
  v("goal_weight", goal_weight, "lambda_i for i >= 2, weight of |p_i - d(T + M dt)|^2, >= 0 (20)");
  v("input_weight", input_weight, "theta_i, weight of |u_i|^2, > 0 (1)");
  v("obstacle_check_distance", obstacle_check_distance,
    "o~, obstacles considered within [m], >= 0 (2.0)");
  v("robot_check_distance", robot_check_distance, "r~, robots considered within [m], >= 0 (2.0)");
  v("axis_limit_fraction", axis_limit_fraction,
    "per-axis bound = fraction * gamma_k, in (0, 1] (1/sqrt 3)");
  v("constraint_tolerance", constraint_tolerance,
    "accepted constraint residue [m, m/s^k], in [0, 1e-2]");
  v("qp", qp, "MPC solver");
}

/// eBVC behind the common Planner interface: every nearby robot and octree leaf box is modelled
/// by its enclosing sphere and treated alike (obstacles as robots); the robot's Voronoi cell,
/// buffered by half of each pair's radius sum, constrains the MPC positions p_0..p_M, which are
/// pulled towards d(T~ + M dt) (Sec. 4.6.3.1). The trajectory is the exact response of the
/// integrator chain to the optimal zero-order-hold inputs: one Bezier of degree continuity + 1 per
/// step (docs/ebvc.md). Throws core::ConfigError for an invalid config and std::invalid_argument
/// when the task's shape does not fit its workspace.
class EbvcPlanner final : public Planner {
 public:
  EbvcPlanner(RobotTask task, EbvcConfig config);
  ~EbvcPlanner() override;
  [[nodiscard]] const char* name() const override { return "ebvc"; }
  [[nodiscard]] const EbvcConfig& config() const { return config_; }

 private:
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;
  // The buffered Voronoi cell of the robot in `snapshot`; nullopt when a site coincides with the
  // robot's sphere centre.
  [[nodiscard]] std::optional<BufferedVoronoiCell> cell(const Snapshot& snapshot) const;

  EbvcConfig config_;
  IntegratorChain chain_;
  geometry::AlignedBox position_bounds_;
  std::vector<double> derivative_limits_;
  Sphere sphere_;  // smallest sphere containing the robot shape R0 (Sec. 4.6.3.3)
  std::unique_ptr<qp::Solver> solver_;
};

}  // namespace mrnav::planning::bvc
