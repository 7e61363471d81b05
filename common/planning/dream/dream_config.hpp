#pragma once
/// Parameters of DREAM (Ch. 6) with the values of Sec. 6.4.1.4 (and of the experiments of
/// Sec. 6.4.2 that fix T_search, tau and T_team) as defaults; see docs/dream.md.

#include "core/config.hpp"
#include "qp/qp.hpp"

#include <string>
#include <vector>

namespace mrnav::planning::dream {

/// Every parameter of Sec. 6.4.1.4 plus T_search, tau and T_team (Sec. 6.4.2.8, 6.4.2.9,
/// 6.4.2.13), and the few implementation parameters the text leaves open (marked "not in the
/// text").
struct DreamConfig {
  // Goal selection (Sec. 6.3.2).
  /// Desired time horizon tau [s], > 0 (Sec. 6.4.2.9: 2.5 s in all later experiments).
  double desired_horizon{2.5};
  /// Static obstacle existence probability threshold p_min in [0, 1]: goal selection avoids
  /// obstacles at least this likely (Sec. 6.4.1.4: 0.1).
  double existence_threshold{0.1};
  /// Time step [s], > 0, of the discretisation of d(t) for the closest point and of the
  /// "small increments" of the goal's collision checks (not in the text).
  double desired_sampling_step{0.01};

  // Discrete search (Sec. 6.3.3).
  /// Maximum speed for search gamma~_1 [m/s], > 0 (Sec. 6.4.1.4: 5.0).
  double search_max_speed{5.0};
  /// Minimum search horizon tau~ [s], > 0 (Sec. 6.4.1.4: 2.0).
  double min_search_horizon{2.0};
  /// Multiplier alpha >= 1 of the minimum time to the goal in the planning horizon
  /// tau' = max(tau~, T' - T_cur, alpha |p - g| / gamma~_1) (Sec. 6.4.1.4: 1.5).
  double horizon_multiplier{1.5};
  /// Speeds s of the FORWARD(s, t) actions [m/s], each > 0 and <= search_max_speed
  /// (Sec. 6.4.1.4: 2.0, 3.5, 4.5).
  std::vector<double> forward_speeds{2.0, 3.5, 4.5};
  /// Durations t of the FORWARD(s, t) actions [s], each > 0, one per speed (Sec. 6.4.1.4:
  /// 0.5 s each).
  std::vector<double> forward_durations{0.5, 0.5, 0.5};
  /// Maximum search duration T_search [s], > 0; when spent, the search returns the best goal
  /// path so far (Sec. 6.4.2.8: 75 ms in all later experiments).
  double search_time_limit{0.075};
  /// Teammate safety enforcement duration T_team [s], >= 0: DSHT violations cost and DSHT
  /// planes constrain only the part of the plan before it (Sec. 6.4.2.13: 1.0 s).
  double teammate_horizon{1.0};
  /// Teammate safety enforcement strategy (Sec. 6.4.2.12, Table 6.14): false = "Cost", the
  /// text's method (DSHT violations are the cost J_team); true = "Constraint": the search
  /// discards every move that starts before T_team and ends beyond a DSHT plane its path did
  /// not already violate at the start; when every path to the goal crosses a plane, the plan
  /// ends at the expanded state closest to the goal (the text does not say; docs/dream.md).
  bool teammate_hard_constraints{false};
  /// Expansion budget of one search, >= 0, 0 = only the time limit (not in the text; a budget
  /// makes benchmarks and tests independent of the machine's speed).
  int max_expansions{0};
  /// Cap the FORWARD speeds and gamma~_1 at the task's per-axis speed limit gamma_1 / sqrt(3)
  /// and at the speed its per-axis acceleration limit gamma_2 / sqrt(3) reaches within the
  /// shortest FORWARD duration, so that the discrete path is one the trajectory can follow
  /// (not in the text; with its gamma_1 = 10 m/s, gamma_2 = 15 m/s the cap is 4.33 m/s;
  /// docs/dream.md "Search speeds").
  bool cap_search_speed{true};

  // Trajectory optimisation (Sec. 6.3.4).
  /// Degree h of every Bezier piece, >= 2 c + 1 (Sec. 6.4.1.4: 13).
  int bezier_degree{13};
  /// Energy weights lambda_k of the integrated squared k-th derivative, k = 1, 2, ... (index
  /// k - 1), each >= 0 (Sec. 6.4.1.4: lambda_1 = 2.8, lambda_2 = 4.2, lambda_4 = 0.2, others 0).
  std::vector<double> energy_weights{2.8, 4.2, 0.0, 0.2};
  /// Position matching weights theta_l of piece l = 1, 2, ... (index l - 1), each >= 0; the
  /// last applies to all later pieces (Sec. 6.4.1.4: 10, 20, 30, then 40).
  std::vector<double> position_weights{10.0, 20.0, 30.0, 40.0};
  /// Velocity matching weights beta_l of piece l = 1, 2, ..., each >= 0; the last applies to
  /// all later pieces (Sec. 6.4.1.4: 10, 20, 30, then 40).
  std::vector<double> velocity_weights{10.0, 20.0, 30.0, 40.0};
  /// Each obstacle and DSHT plane is tightened by min(this, a quarter of the discrete path's
  /// clearance from it) [m], >= 0, so that solver tolerances never become contact; the discrete
  /// path stays feasible (not in the text).
  double constraint_tightening{1e-4};
  /// Drop the DSHT planes of a piece that cannot bind on the box its control points are held in
  /// (prunePlanes(), the rule of async RLSS; not in the text; docs/dream.md "Teammate plane
  /// pruning"). The returned plan still satisfies every plane.
  bool prune_teammate_planes{true};
  /// Trajectory optimisation solver (docs/dream.md "Solver").
  qp::SolverSettings qp{};
  /// When the solver returns anything but optimal (or a stop), solve again with ALGLIB's dense
  /// IPM (not in the text; docs/dream.md "Solver").
  bool qp_fallback{true};

  template <class V>
  void visitFields(V& v);
  /// Reports every out-of-range field.
  void validate(core::Violations& out, const std::string& path) const;
};

template <class V>
void DreamConfig::visitFields(V& v) {
  v("desired_horizon", desired_horizon, "desired time horizon tau [s], > 0 (Sec. 6.4.2.9: 2.5)");
  v("existence_threshold", existence_threshold,
    "goal selection existence probability threshold p_min, in [0, 1] (Sec. 6.4.1.4: 0.1)");
  v("desired_sampling_step", desired_sampling_step,
    "time step of d(t) sampling in goal selection [s], > 0 (not in the text)");
  v("search_max_speed", search_max_speed, "maximum speed for search gamma~_1 [m/s], > 0 (5.0)");
  v("min_search_horizon", min_search_horizon, "minimum search horizon tau~ [s], > 0 (2.0)");
  v("horizon_multiplier", horizon_multiplier,
    "multiplier alpha of |p - g| / gamma~_1 in the planning horizon, >= 1 (1.5)");
  v("forward_speeds", forward_speeds,
    "FORWARD speeds s [m/s], each in (0, search_max_speed] (Sec. 6.4.1.4: [2.0, 3.5, 4.5])");
  v("forward_durations", forward_durations,
    "FORWARD durations t [s], each > 0, one per speed (Sec. 6.4.1.4: [0.5, 0.5, 0.5])");
  v("search_time_limit", search_time_limit,
    "maximum search duration T_search [s], > 0 (Sec. 6.4.2.8: 0.075)");
  v("teammate_horizon", teammate_horizon,
    "teammate safety enforcement duration T_team [s], >= 0 (Sec. 6.4.2.13: 1.0)");
  v("teammate_hard_constraints", teammate_hard_constraints,
    "DSHT planes as search constraints, the 'Constraint' strategy of Sec. 6.4.2.12 (false: cost)");
  v("max_expansions", max_expansions, "search expansion budget, >= 0, 0 = time limit only");
  v("cap_search_speed", cap_search_speed,
    "cap search speeds at what the per-axis QP limits can follow (not in the text)");
  v("bezier_degree", bezier_degree, "Bezier piece degree h, >= 2c + 1 (Sec. 6.4.1.4: 13)");
  v("energy_weights", energy_weights,
    "lambda_k for derivative k = 1.. (Sec. 6.4.1.4: [2.8, 4.2, 0, 0.2])");
  v("position_weights", position_weights,
    "theta_l per piece, last repeats (Sec. 6.4.1.4: [10, 20, 30, 40])");
  v("velocity_weights", velocity_weights,
    "beta_l per piece, last repeats (Sec. 6.4.1.4: [10, 20, 30, 40])");
  v("constraint_tightening", constraint_tightening,
    "obstacle/DSHT plane tightening [m], >= 0 (not in the text)");
  v("prune_teammate_planes", prune_teammate_planes,
    "drop DSHT planes that cannot bind on a piece's control point box (not in the text)");
  v("qp", qp, "trajectory optimisation solver");
  v("qp_fallback", qp_fallback,
    "re-solve a failed QP with alglib_dense_ipm (not in the text)");
}

}  // namespace mrnav::planning::dream
