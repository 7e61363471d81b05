#pragma once
/// Parameters of RLSS (Ch. 4) with the values of Sec. 4.6 as defaults; see docs/rlss.md.

#include "core/config.hpp"
#include "qp/qp.hpp"

#include <string>
#include <vector>

namespace mrnav::planning::rlss {

/// Pieces whose durations one temporal rescaling multiplies (Sec. 4.5.4 scales "the durations
/// of pieces").
enum class RescalingMode {
  kAllPieces,    ///< every piece, including the first (the text; default)
  kAllButFirst,  ///< every piece but the first, which keeps T1 = s (all of a one-piece plan)
};
[[nodiscard]] const char* toString(RescalingMode m);
[[nodiscard]] bool parseEnum(const std::string& text, RescalingMode& m);

/// When piece 1's acceleration is bounded inside the QP (not in the text; docs/rlss.md
/// "First-piece acceleration bound").
enum class FirstPieceBound {
  kOff,     ///< never: the text's QP, limits only through temporal rescaling
  kRetry,   ///< only when the text's rescaling fails with piece 1 violating or infeasible
  kAlways,  ///< in every solve; an infeasible solve is stretched like a limit violation
};
[[nodiscard]] const char* toString(FirstPieceBound m);
[[nodiscard]] bool parseEnum(const std::string& text, FirstPieceBound& m);

/// Shape of the preferred distance cost J_pref (Alg. 3 line 19).
enum class PreferredDistanceMode {
  kTwoSided,  ///< alpha sum (n.f(dt) + a + p~)^2, the text: also pulls far robots towards p~
  kOneSided,  ///< alpha sum max(0, n.f(dt) + a + p~)^2: only being closer than p~ costs
};
[[nodiscard]] const char* toString(PreferredDistanceMode m);
[[nodiscard]] bool parseEnum(const std::string& text, PreferredDistanceMode& m);

/// What the goal of Alg. 1 is one planning horizon ahead of (eq. 4.9's T~ + tau).
enum class GoalTimeReference {
  kClock,     ///< the current timestamp T~ (the text): a late robot's goal runs ahead of it
  kProgress,  ///< the robot's progress along d(t), capped at T~ (see RlssConfig::goal_time_reference)
  /// T~, and when the search cannot reach that goal, select and search again from progress
  kProgressWhenUnreached,
};
[[nodiscard]] const char* toString(GoalTimeReference m);
[[nodiscard]] bool parseEnum(const std::string& text, GoalTimeReference& m);

/// Which algorithm RlssPlanner runs (docs/rlss.md "Dissertation preset").
enum class RlssPreset {
  kDefault,       ///< the fields as set
  kDissertation,  ///< the published algorithm: effectiveConfig() overrides the additions
};
[[nodiscard]] const char* toString(RlssPreset m);
[[nodiscard]] bool parseEnum(const std::string& text, RlssPreset& m);

/// How temporal rescaling decides whether a trajectory meets the dynamic limits (Sec. 4.5.4).
enum class ValidityCheck {
  kExact,    ///< for every t: hull bounds refined by de Casteljau subdivision (default)
  kSampled,  ///< at t = 0, kValiditySamplePeriod, ... and each piece's end (the public code)
};
[[nodiscard]] const char* toString(ValidityCheck m);
[[nodiscard]] bool parseEnum(const std::string& text, ValidityCheck& m);
/// Sampling period of ValidityCheck::kSampled [s] (the public RLSS examples' 0.01 s).
inline constexpr double kValiditySamplePeriod = 0.01;

/// Every parameter of Sec. 4.6 (l. 2516-2560, 4.6.2, 4.6.3) with the dissertation's value as the
/// default, plus the few implementation parameters the text leaves open (marked "not in the text").
struct RlssConfig {
  /// kDissertation runs the published algorithm: the planner uses effectiveConfig(*this),
  /// which turns every addition below off (the keys it names are ignored) and keeps the
  /// parameters of Sec. 4.6, the ablation switches and validity_check as set.
  RlssPreset preset{RlssPreset::kDefault};

  // Goal selection (Alg. 1, eq. 4.9).
  /// Desired planning horizon tau [s], > 0 (Sec. 4.6: 5 s).
  double planning_horizon{5.0};
  /// Safety distance D of goal selection [m], >= 0 (Sec. 4.6: 0.2 m).
  double safety_distance{0.2};
  /// Time increment of the linear search of eq. 4.9 [s], > 0 (not in the text: "small increments").
  double goal_search_time_step{0.01};
  /// What the goal is one planning horizon ahead of (not in the text, which uses T~: kClock).
  /// kProgress measures the horizon from the robot's progress time: the timestamp of the point
  /// of d(t) closest to p within [previous progress, previous progress + tau] (monotone, kept
  /// between calls), capped at T~. A robot that fell behind its desired trajectory then gets a
  /// goal tau ahead of where it is along d(t) instead of one far down a maze corridor, beyond
  /// the reach of the search budget. kProgressWhenUnreached (default) keeps the text's goal
  /// whenever the search reaches it (docs/rlss.md "Goal time reference").
  GoalTimeReference goal_time_reference{GoalTimeReference::kProgressWhenUnreached};

  // Discrete planning (Alg. 2).
  /// Step size sigma of the search grid [m], > 0 (Sec. 4.6.2/4.6.3: 0.77 m).
  double search_step{0.77};
  /// Safety duration s: duration of the first (prepended) piece [s], >= replanning_period
  /// (Sec. 4.6: 0.11 s).
  double safety_duration{0.11};
  /// Replanning period delta-t shared by all robots [s], > 0 (Sec. 4.6: 0.1 s).
  double replanning_period{0.1};
  /// Budget of best-effort A* state expansions per call, > 0; when spent, the search returns the
  /// path to the state heuristically closest to the goal (not in the text: A* is unbounded there).
  int max_search_expansions{5000};
  /// When a search spends its budget and its best state is the robot's own position (stuck in
  /// a pocket), search once more with max_search_expansions times this, >= 1, 1 = never (not in
  /// the text, whose A* is unbounded; docs/rlss.md "Best effort").
  int stuck_search_factor{8};
  /// Path hysteresis h, >= 0, 0 = off (default; not in the text). When the search reaches the goal, the
  /// previous call's discrete path (entered by the shortest free shortcut from p, extended to a
  /// moved goal by a free segment) replaces the new one if it is at most (1 + h) times as long
  /// and every segment is still free. Without it a robot between two near-equal routes around an
  /// obstacle can flip between them at every call (the grid is aligned to p, so route costs
  /// change as it moves) and oscillate in place (docs/rlss.md "Path hysteresis").
  double path_hysteresis{0.0};
  /// Path hysteresis used instead while the robot is stalled, >= 0, 0 = never (not in the
  /// text; docs/rlss.md "Path hysteresis"): every position of the last stall_window seconds lies
  /// within stall_distance of p and p is farther than stall_distance from the end of d(t).
  double stall_path_hysteresis{0.1};
  /// Window of the stall test [s], > 0.
  double stall_window{3.0};
  /// Radius of the stall test [m], > 0.
  double stall_distance{1.0};
  /// Segments longer than this are split into equal collinear parts before durations are
  /// assigned [m], >= 0, 0 = never (not in the text; the public code splits segments to reach
  /// a piece count). Without it a long REACHGOAL piece through a forest corridor forbids any
  /// lateral velocity at its start (its second control point lies v * T / h away), and the
  /// 0.11 s first piece cannot absorb it: most planning failures (docs/rlss.md).
  double max_segment_length{3.0};
  /// Lower bound of every piece duration but the first [s], >= 0, 0 = none (not in the text,
  /// whose Alg. 2 gives a segment of length l the duration T l / total). A robot 1-3 mm from its
  /// goal otherwise gets a REACHGOAL piece of 0.3-0.8 ms, on which the QP solver stops at its
  /// iteration limit (docs/rlss.md "Minimum piece duration").
  double min_piece_duration{0.05};
  /// Ablation switch of Sec. 4.6.2: prepend e0 = e1 with duration s (Alg. 2 line 4).
  bool prepend{true};

  // Trajectory optimisation (Alg. 3).
  /// Degree h of the Bezier pieces, >= 2 * continuity + 1 (Sec. 4.6.2/4.6.3: 12).
  int bezier_degree{12};
  /// Obstacle check distance o~ [m], > 0: obstacles farther from a piece's sweep are not
  /// constrained against (Sec. 4.6.2/4.6.3: 1.0 m).
  double obstacle_check_distance{1.0};
  /// Extend o~ for the pieces whose sweep is R(p) (piece 1 after the prepend, and both pieces of
  /// the stop-in-cell fallback) to the braking distance |v|^2 / (2 gamma_2) + |v| delta-t, so
  /// that a piece that has to brake from speed cannot leave the region its planes cover and
  /// reach an unconstrained obstacle (not in the text; docs/rlss.md "Braking reach").
  bool obstacle_braking_reach{true};
  /// After each QP solve, check that every piece's control-point hull (grown by the shape)
  /// reaches no map obstacle without a plane on that piece; add the missing planes and solve
  /// again (not in the text: Alg. 3 constrains a piece only against obstacles within o~ of its
  /// sweep, while the piece itself may leave that region; docs/rlss.md "Obstacle cover").
  bool obstacle_cover_check{true};
  /// Robot check distance r~ [m], > 0: robots farther from R(p) are not constrained against
  /// (Sec. 4.6.2/4.6.3: 2.0 m).
  double robot_check_distance{2.0};
  /// Integrated squared derivative weights lambda_k for derivative k = 1, 2, ... (index k - 1),
  /// each >= 0 (Sec. 4.6: lambda_1 = 2.0 velocity, lambda_2 = 2.8 acceleration).
  std::vector<double> energy_weights{2.0, 2.8};
  /// Endpoint deviation weights theta_i of piece i = 1, 2, ... (index i - 1), each >= 0; the last
  /// entry applies to all later pieces (Sec. 4.6: 0, 150, 240, 300 for i >= 4).
  std::vector<double> endpoint_weights{0.0, 150.0, 240.0, 300.0};
  /// Preferred distance to objects p~ [m], >= 0 (Sec. 4.6: 0.6 m).
  double preferred_distance{0.6};
  /// Preferred distance cost weight alpha, >= 0 (Sec. 4.6: 0.3).
  double preferred_distance_weight{0.3};
  /// Ablation switch of Sec. 4.6.2: add the preferred distance cost term J_pref (Alg. 3 l. 18-19).
  bool preferred_distance_cost{true};
  /// Shape of J_pref (two_sided is the text's squared distance, weight alpha; one_sided is not
  /// in the text, weight `preferred_distance_one_sided_weight`; docs/rlss.md "Safety terms").
  PreferredDistanceMode preferred_distance_mode{PreferredDistanceMode::kOneSided};
  /// Weight of the one-sided J_pref, >= 0 (not in the text; tuned on Table 4.3 exp. 1).
  double preferred_distance_one_sided_weight{30.0};
  /// Each collision-avoidance and workspace constraint is tightened by min(this, a quarter of
  /// the separation the discrete path has from it) [m], >= 0, so that solver tolerances never
  /// turn into contact; the discrete path stays feasible (Remark 2). Not in the text.
  double constraint_tightening{1e-4};
  /// When the selected goal is the end of the desired trajectory (T' = T) and the discrete path
  /// reaches it, the last piece ends at rest (derivatives 1..c zero). Not in the text: without it
  /// the durations of Alg. 2 line 6 (total length / gamma_1 once T' < T~) make robots pass their
  /// goals at speed and fail to turn back (docs/rlss.md).
  bool stop_at_desired_end{true};
  /// Braking reserve (not in the text; docs/rlss.md "Braking reserve"): penalise, at
  /// t = min(delta-t, T1), a speed towards any robot BSVM above sqrt(2 a g), g being the distance
  /// to the plane and a = braking_fraction * gamma_2, so that the robot can still stop inside its
  /// cell at the next iteration. Without it robots keep full speed until a plane is 0.37 m away
  /// and the next first piece (0.11 s) cannot brake within the acceleration limit: the
  /// dynamics_violated failures that let teammates collide. Needs continuity >= 1 and gamma_2.
  bool braking_reserve{true};
  /// Velocity-aware teammate planes (not in the text; off by default; docs/rlss.md
  /// "Velocity-aware teammate planes"): when a teammate's SVM asks either robot of the pair to
  /// brake harder than robot_plane_braking_fraction * gamma_2, use the plane turned from the
  /// pair's last plane towards the SVM as far as both can brake, splitting the gap by their
  /// braking distances (teammatePlane()). Needs more sensing than Sec. 4.5 allows: teammate
  /// velocities (finite differences of sensed positions) and identities (the pair's canonical
  /// order and its last plane), and every teammate running the same setting, so that both
  /// robots of a pair compute the same plane.
  bool velocity_aware_robot_planes{false};
  /// Async RLSS (not in the text; docs/dsht.md "Pruning in async RLSS"): box the control points
  /// of each piece in its reach region (the box of the path from p to the piece's end grown by
  /// gamma_1 times the piece's duration) and drop the DSHT planes that cannot bind there (the region lies in the plane's
  /// half-space, or another kept plane implies it on the region). The QP's feasible set within
  /// the boxes is unchanged, and every solution is still verified against every plane.
  bool prune_teammate_planes{true};
  /// Share of gamma_2 in (0, 1] the teammate-plane choice lets either robot brake at.
  double robot_plane_braking_fraction{0.5};
  /// Also apply the braking reserve to the obstacle planes of the first piece (those of R(p)).
  bool braking_reserve_obstacles{true};
  /// For the pieces whose sweep is R(p), replace an obstacle SVM that asks more braking than
  /// braking_fraction * gamma_2 by the separating plane (snapped SVM or axis-aligned face
  /// plane) that asks least: near an obstacle's corner the SVM turns towards the velocity.
  /// Not in the text (docs/rlss.md "Velocity-aware obstacle planes").
  bool velocity_aware_obstacle_planes{true};
  /// Fraction of gamma_2 the braking reserve assumes, in (0, 1] (margin for turning).
  double braking_fraction{0.3};
  /// Weight of the squared speed excess of the braking reserve [1/(m/s)^2 cost units], >= 0.
  double braking_weight{1000.0};

  // Temporal rescaling (Sec. 4.5.4).
  /// Factor > 1 that multiplies every piece duration per rescaling (not in the text; the public
  /// RLSS examples use 1.2).
  double rescaling_factor{1.2};
  /// How the dynamic limits are checked after each solve (see ValidityCheck; the text does not
  /// say, the public RLSS code samples).
  ValidityCheck validity_check{ValidityCheck::kExact};
  /// Which piece durations a temporal rescaling multiplies (see RescalingMode).
  RescalingMode rescaling_mode{RescalingMode::kAllPieces};
  /// When rescaling fails, retry it from the first solution keeping T1 = s (all_but_first).
  /// Not in the text: the two modes fail in different situations (docs/rlss.md).
  bool retry_keeping_first_piece{true};
  /// Warm start of the rescaling (not in the text; docs/rlss.md "Rescaling warm start"): with
  /// rescaling_mode all_pieces, start from the Alg. 2 durations already stretched by
  /// rescaling_factor^(k - 1), k being the rescalings the last nominal plan needed, with the
  /// budget reduced by as much; when that attempt fails, the text's rescaling runs from Alg. 2's
  /// durations. Saves re-solves when every call needs about the same stretch.
  bool rescaling_warm_start{true};
  /// Bound piece 1's acceleration inside the QP by a polytope within the gamma_2 ball (see
  /// FirstPieceBound). The soft terms acting at delta-t (preferred distance, braking reserve)
  /// otherwise ask piece 1 for more than gamma_2, which no stretch of the durations removes.
  /// Not in the text (docs/rlss.md "First-piece acceleration bound").
  FirstPieceBound first_piece_bound{FirstPieceBound::kRetry};
  /// Braking-segment retry (not in the text; docs/rlss.md "Braking-segment retry"): when the
  /// nominal plan fails and the robot moves at least 0.5 m/s, plan once more along the path
  /// p, p, e, then best-effort A* from e, where e = p + d v / |v| lies at the braking distance
  /// d = |v|^2 / (2 braking_segment_fraction gamma_2) ahead, if the sweep p -> e is free. The
  /// search from p ignores the velocity and may turn at p into a sweep whose obstacle planes
  /// ask more than gamma_2; this path first goes on along the velocity. Needs c >= 1 and gamma_2.
  bool braking_segment_retry{true};
  /// Share of gamma_2 in (0, 1] that sizes the braking segment of braking_segment_retry.
  double braking_segment_fraction{0.5};
  /// When the optimisation or the rescaling fails, plan a stop inside the current cell instead
  /// (path p, p, p: piece 1 of duration s under the teammate BSVMs, piece 2 ending at rest, both
  /// under the obstacle planes of R(p)); returned as a successful plan flagged `fallback`.
  /// Not in the text, where a failed call keeps the previous plan (docs/rlss.md).
  bool stop_in_cell_fallback{true};
  /// When even the stop inside the cell breaks a dynamic limit, brake with the teammate BSVMs of
  /// piece 1 as soft constraints (slack weight 1e6, obstacle planes stay hard), i.e. as hard as
  /// the limits allow with the least intrusion; flagged in the message. Not in the text (the
  /// public RLSS code falls back to a soft QP in the same way).
  bool soft_stop_fallback{true};
  /// Number of rescalings before the iteration fails, >= 0 (not in the text; the public RLSS
  /// examples use 6-10).
  int max_rescalings{10};

  /// Trajectory optimisation solver.
  qp::SolverSettings qp;

  template <class V>
  void visitFields(V& v);
  void validate(core::Violations& out, const std::string& path) const;

  /// theta_i for piece index i (0-based), repeating the last entry; 0 when the list is empty.
  [[nodiscard]] double endpointWeight(std::size_t piece) const;
};

/// `config` with the preset applied: for RlssPreset::kDissertation every addition to the text
/// off (goal from the clock, unbounded A*, no hysteresis, segment splitting or minimum piece
/// duration, the text's two-sided J_pref, no braking reserve, velocity-aware planes, obstacle
/// reach or cover check, no stop at the desired end, the text's rescaling without warm start,
/// retries or first-piece bound, no fallbacks: a failed call keeps the previous plan; obstacle
/// boxes are not merged); `config` itself otherwise.
[[nodiscard]] RlssConfig effectiveConfig(const RlssConfig& config);

template <class V>
void RlssConfig::visitFields(V& v) {
  v("preset", preset,
    "default, or dissertation (the published algorithm, every addition off; docs/rlss.md)");
  v("planning_horizon", planning_horizon, "desired planning horizon tau [s], > 0 (Sec. 4.6: 5)");
  v("safety_distance", safety_distance,
    "goal selection safety distance D [m], >= 0 (Sec. 4.6: 0.2)");
  v("goal_search_time_step", goal_search_time_step,
    "time step of the eq. 4.9 linear search [s], > 0");
  v("goal_time_reference", goal_time_reference,
    "goal tau ahead of: clock (T~, the text), progress, progress_when_unreached");
  v("search_step", search_step, "search grid step sigma [m], > 0 (Sec. 4.6.2: 0.77)");
  v("safety_duration", safety_duration,
    "safety duration s [s], >= replanning_period (Sec. 4.6: 0.11)");
  v("replanning_period", replanning_period, "replanning period delta-t [s], > 0 (Sec. 4.6: 0.1)");
  v("max_search_expansions", max_search_expansions, "best-effort A* expansion budget, > 0");
  v("stuck_search_factor", stuck_search_factor,
    "budget multiplier of the one retry when the search cannot leave p, >= 1");
  v("path_hysteresis", path_hysteresis,
    "keep the previous route while at most (1 + h) x the new one, >= 0, 0 = off");
  v("stall_path_hysteresis", stall_path_hysteresis,
    "path hysteresis while stalled, >= 0, 0 = never (not in the text)");
  v("stall_window", stall_window, "stall test window [s], > 0");
  v("stall_distance", stall_distance, "stall test radius [m], > 0");
  v("max_segment_length", max_segment_length,
    "split longer segments into equal parts [m], >= 0, 0 = off");
  v("min_piece_duration", min_piece_duration,
    "lower bound of the durations of pieces 2.. [s], >= 0, 0 = none (not in the text)");
  v("prepend", prepend, "prepend e0 = e1 with duration s (Alg. 2 line 4; ablation Sec. 4.6.2)");
  v("bezier_degree", bezier_degree, "Bezier piece degree h, >= 2c + 1 (Sec. 4.6.2: 12)");
  v("obstacle_check_distance", obstacle_check_distance,
    "obstacle check distance o~ [m], > 0 (1.0)");
  v("obstacle_braking_reach", obstacle_braking_reach,
    "extend o~ to the braking distance for the pieces whose sweep is R(p) (not in the text)");
  v("obstacle_cover_check", obstacle_cover_check,
    "re-solve with the planes of obstacles a piece's hull reaches outside o~ (not in the text)");
  v("robot_check_distance", robot_check_distance, "robot check distance r~ [m], > 0 (2.0)");
  v("energy_weights", energy_weights, "lambda_k for derivative k = 1.. (Sec. 4.6: [2.0, 2.8])");
  v("endpoint_weights", endpoint_weights,
    "theta_i per piece, last repeats (Sec. 4.6: [0, 150, 240, 300])");
  v("preferred_distance", preferred_distance, "preferred distance to objects p~ [m], >= 0 (0.6)");
  v("preferred_distance_weight", preferred_distance_weight,
    "preferred distance weight alpha, >= 0 (0.3)");
  v("preferred_distance_cost", preferred_distance_cost,
    "add J_pref (Alg. 3 l. 18-19; ablation Sec. 4.6.2)");
  v("preferred_distance_mode", preferred_distance_mode,
    "J_pref shape: two_sided (the text) or one_sided (only closer than p~ costs)");
  v("preferred_distance_one_sided_weight", preferred_distance_one_sided_weight,
    "weight of the one-sided J_pref, >= 0 (not in the text: 30)");
  v("constraint_tightening", constraint_tightening,
    "collision/workspace constraint tightening [m], >= 0");
  v("stop_at_desired_end", stop_at_desired_end,
    "end at rest when the goal is the desired trajectory's end");
  v("velocity_aware_robot_planes", velocity_aware_robot_planes,
    "turn a teammate plane from the pair's last one towards the SVM only as far as both robots "
    "can brake (not in the text; needs teammate velocities and identities)");
  v("prune_teammate_planes", prune_teammate_planes,
    "async RLSS: box each piece in its reach region and drop the DSHT planes that cannot bind "
    "there (not in the text; docs/dsht.md)");
  v("robot_plane_braking_fraction", robot_plane_braking_fraction,
    "share of gamma_2 the velocity-aware teammate plane lets a robot brake at, in (0, 1]");
  v("braking_reserve", braking_reserve,
    "penalise approach speeds to robot BSVMs above sqrt(2 a g) (not in the text)");
  v("braking_reserve_obstacles", braking_reserve_obstacles,
    "also apply the braking reserve to the obstacle planes of the first piece");
  v("velocity_aware_obstacle_planes", velocity_aware_obstacle_planes,
    "on pieces at R(p), use the separating obstacle plane that asks least braking when the SVM "
    "asks more than braking_fraction * gamma_2 (not in the text)");
  v("braking_fraction", braking_fraction, "a = braking_fraction * gamma_2, in (0, 1]");
  v("braking_weight", braking_weight, "weight of the braking-reserve slack, >= 0");
  v("validity_check", validity_check,
    "dynamic-limit check: exact (every t) or sampled (every 0.01 s, the public code)");
  v("rescaling_factor", rescaling_factor, "duration multiplier per temporal rescaling, > 1");
  v("rescaling_mode", rescaling_mode,
    "pieces a rescaling stretches: all_pieces (the text), all_but_first");
  v("rescaling_warm_start", rescaling_warm_start,
    "start rescaling one step below the last plan's stretch (all_pieces; not in the text)");
  v("retry_keeping_first_piece", retry_keeping_first_piece,
    "on rescaling failure retry with T1 = s kept");
  v("first_piece_bound", first_piece_bound,
    "bound piece 1's acceleration in the QP: off, retry (after a failed rescaling), always "
    "(not in the text)");
  v("braking_segment_retry", braking_segment_retry,
    "on failure plan again along a braking segment p -> p + d v / |v| first (not in the text)");
  v("braking_segment_fraction", braking_segment_fraction,
    "share of gamma_2 that sizes the braking segment d = |v|^2 / (2 f gamma_2), in (0, 1]");
  v("stop_in_cell_fallback", stop_in_cell_fallback,
    "on optimisation/rescaling failure plan a stop inside the current cell (not in the text)");
  v("soft_stop_fallback", soft_stop_fallback,
    "if no stop fits the cell, brake with soft teammate planes (not in the text)");
  v("max_rescalings", max_rescalings, "temporal rescalings before failing, >= 0");
  v("qp", qp, "trajectory optimisation solver");
}

}  // namespace mrnav::planning::rlss
