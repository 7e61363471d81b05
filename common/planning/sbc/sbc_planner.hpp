#pragma once
/// The SBC baseline of the DREAM comparisons (Sec. 6.4.3.3, Tables 6.16-6.17): the robot tracks
/// an intermediate goal on its desired trajectory (the goal selection of Sec. 6.3.2, as for every
/// baseline, Sec. 6.4.3) with a double integrator whose acceleration is made safe by the safety
/// barrier certificates of Wang, Ames and Egerstedt (dissertation ref. [121],
/// control::SafetyBarrierFilter) against teammates, static obstacles and dynamic obstacles, all
/// as the smallest spheres containing their boxes (Sec. 6.4.3.3). SBC is a short-horizon
/// controller that runs at > 50 Hz; behind the receding-horizon Planner interface one plan()
/// call rolls the filtered loop out at that rate (`control_step`) over the plan, with the
/// dynamic obstacles (current sensed position and velocity, no behaviour models) and the
/// teammates moving at constant velocity and the static obstacles fixed (docs/sbc_planner.md).

#include <map>
#include <string>
#include <vector>

#include "control/sbc.hpp"
#include "core/config.hpp"
#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"

namespace mrnav::planning::sbc {

/// Parameters of the SBC baseline. Sec. 6.4.3.3 gives none besides the sphere shapes (and the
/// [0.1, 0.2] m robots of the scenarios); the defaults are MRNAV's choices, documented in
/// docs/sbc_planner.md. The acceleration bound is not a parameter: alpha_i is the task's gamma_2
/// per axis divided by sqrt(3) (the box inscribed in the norm ball), and the teammates' lower
/// bound is the ego's own (homogeneous team, Sec. 7.2.3 / App. C.6).
struct SbcPlannerConfig {
  /// The scenario's replanning period [s], > 0; owned by the run (PlannerContext).
  double replanning_period{0.1};
  /// Shortest plan [s], > 0: a plan lasts max(horizon, replanning_period), so it covers the time
  /// until the next plan takes effect (the lab's per-robot periods are at most
  /// replanning_period).
  double horizon{0.5};
  /// Period of the rolled-out SBC loop [s], > 0: the filter is evaluated this often
  /// along the plan (Sec. 6.4.3.3: SBC runs at > 50 Hz and assumes constant obstacle velocities
  /// for < 20 ms).
  double control_step{0.02};
  /// tau of the goal selection [s], > 0 (Sec. 6.3.2; DREAM's 2.5 s, Sec. 6.4.2.9).
  double desired_horizon{2.5};
  /// p_min in [0, 1]: goal selection avoids, and the barrier includes, the static obstacles at
  /// least this likely (DREAM's 0.1, Sec. 6.4.1.4).
  double existence_threshold{0.1};
  /// Sampling step of d(t) in goal selection [s], > 0.
  double desired_sampling_step{0.01};
  /// k_p of the nominal controller u = sat_alpha(k_v (v_ref - v)), v_ref = k_p (g - p) capped
  /// at max_speed, g the selected goal [1/s], > 0.
  double position_gain{1.0};
  /// k_v of the nominal controller [1/s], > 0; k_v = 4 k_p is critically damped.
  double velocity_gain{4.0};
  /// Speed cap of v_ref [m/s], > 0; the task's gamma_1 caps it too.
  double max_speed{2.0};
  /// gamma of the barrier condition h' >= -gamma h^3 [s/m^2], > 0 (control::SbcConfig).
  double gamma{0.2};
  /// Added to the sum of the two sphere radii to give the safety distance D_s [m], >= 0.
  double margin{0.05};
  /// Neighbours farther than this beyond D_s get no barrier row [m], > 0.
  double sensing_range{3.0};
  /// QP solver of the filter: `active_set` or a qp::Backend name (control::SbcConfig).
  std::string solver{"active_set"};

  template <class V>
  void visitFields(V& v) {
    v("replanning_period", replanning_period, "scenario replanning period [s], owned by the run");
    v("horizon", horizon,
      "shortest plan [s], > 0; plans last max(horizon, replanning_period) (0.5)");
    v("control_step", control_step, "period of the rolled-out SBC loop [s], > 0 (0.02)");
    v("desired_horizon", desired_horizon, "goal selection tau [s], > 0 (Sec. 6.4.2.9: 2.5)");
    v("existence_threshold", existence_threshold,
      "p_min of goal selection and of the obstacles the barrier sees, in [0, 1] (0.1)");
    v("desired_sampling_step", desired_sampling_step,
      "goal selection sampling step [s], > 0 (0.01)");
    v("position_gain", position_gain, "k_p of v_ref = k_p (g - p) [1/s], > 0 (1)");
    v("velocity_gain", velocity_gain, "k_v of u = k_v (v_ref - v) [1/s], > 0 (4)");
    v("max_speed", max_speed, "speed cap of v_ref [m/s], > 0 (2); gamma_1 caps it too");
    v("gamma", gamma, "barrier decay rate of h' >= -gamma h^3 [s/m^2], > 0 (0.2)");
    v("margin", margin, "added to the radius sum to give D_s [m], >= 0 (0.05)");
    v("sensing_range", sensing_range, "neighbours beyond D_s + this get no row [m], > 0 (3)");
    v("solver", solver, "active_set | a qp backend name");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// What the last plan() did (tests, diagnostics).
struct SbcDiagnostics {
  Vector3 goal{Vector3::Zero()};  ///< the selected intermediate goal g [m]
  int steps{0};                   ///< control steps rolled out
  int modified_steps{0};          ///< steps where the filter changed the nominal acceleration
  int braking_steps{0};           ///< steps where the filter's QP was infeasible (braking)
  int neighbours{0};              ///< spheres given to the filter (static + moving)
  double min_h{0.0};              ///< smallest barrier value seen over the rollout [m/s]
};

/// The SBC baseline behind the Planner interface. Supports continuity 1 (piecewise constant
/// acceleration, one quadratic Bezier per control step) and 2 (the acceleration ramps linearly to
/// each filtered value over a step, one cubic per step, so the plan is C^2 and starts at the
/// current acceleration); other continuities are rejected with std::invalid_argument. Teammate
/// velocities (Snapshot::robots carries positions only) are finite differences of the sensed
/// positions between consecutive plan() calls, so the planner keeps per-teammate state.
/// A plan whose first control step braked (infeasible barrier QP) is returned as a fallback.
class SbcPlanner final : public Planner {
 public:
  /// Throws core::ConfigError for an invalid config, std::invalid_argument for an unsupported
  /// continuity or a task without gamma_1 and gamma_2.
  SbcPlanner(RobotTask task, SbcPlannerConfig config);
  [[nodiscard]] const char* name() const override { return "sbc"; }
  [[nodiscard]] const SbcPlannerConfig& config() const { return config_; }
  [[nodiscard]] const SbcDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  struct TeammateTrack {
    double time{0.0};
    Vector3 center{Vector3::Zero()};
    Vector3 velocity{Vector3::Zero()};
  };
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;
  /// Spheres of the static obstacles the rollout can reach; appended to `out`.
  void staticSpheres(const Snapshot& snapshot, std::vector<control::SbcNeighbour>& out);
  /// Spheres of the teammates and dynamic obstacles at the snapshot time; appended to `out`.
  void movingSpheres(const Snapshot& snapshot, std::vector<control::SbcNeighbour>& out);

  SbcPlannerConfig config_;
  control::SafetyBarrierFilter filter_;
  Vector3 shape_offset_{Vector3::Zero()};  ///< centre of the task's shape R0 [m]
  double shape_radius_{0.0};               ///< radius of the smallest sphere containing R0 [m]
  double max_speed_{0.0};                  ///< min(max_speed, gamma_1) [m/s]
  double duration_{0.0};                   ///< max(horizon, replanning_period) [s]
  int steps_{1};  ///< control steps per plan: ceil(duration / control_step)
  std::map<RobotId, TeammateTrack> teammates_;
  std::vector<map::ObstacleBox> boxes_;  ///< scratch
  SbcDiagnostics diagnostics_;
};

}  // namespace mrnav::planning::sbc
