#pragma once
/// Trajectory optimisation of RLSS (Sec. 4.5.3, Alg. 3): a QP over the control points of an
/// L-piece Bezier spline with workspace, buffered-SVM robot-robot (first piece) and
/// robot-obstacle (per piece) constraints, continuity constraints, and energy, endpoint deviation
/// and preferred distance costs.

#include "collision/separating_hyperplane.hpp"
#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"
#include "planning/rlss/discrete_search.hpp"
#include "planning/rlss/rlss_config.hpp"
#include "planning/teammate_plane_pruning.hpp"
#include "qp/qp.hpp"
#include "splines/piecewise_bezier.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mrnav::planning::rlss {

/// Inputs of Alg. 3 that do not depend on the piece durations. References must outlive the
/// optimiser's use of them (until the next setConstraints()).
struct OptimizationInput {
  const DiscretePath* path{nullptr};                ///< e0..eL and T1..TL (Alg. 2)
  const std::vector<SensedRobot>* robots{nullptr};  ///< S (may be null)
  const map::ObstacleMap* obstacles{nullptr};       ///< O (may be null)
  /// Current state: state[k] is the k-th derivative, k = 0..c (state[0] = p = e0).
  std::vector<Vector3> state;
  geometry::AlignedBox shape;      ///< R0
  geometry::AlignedBox workspace;  ///< W
  /// Constrain derivatives 1..c at the end of the last piece to zero (stop_at_desired_end).
  bool end_at_rest{false};
  /// Separating planes to use instead of svm(R(p), robots[k]) (velocity_aware_robot_planes;
  /// same size as robots, ego robot on the negative side), or null for the SVMs (Alg. 3).
  const std::vector<collision::Separation>* robot_separations{nullptr};
  /// Asynchronous RLSS: DSHT hyperplanes (ego on the negative side, unbuffered) that every
  /// piece must satisfy, buffered by the shape, in place of the robot BSVMs of piece 1
  /// (`robots` then only serve the other stages); null = Alg. 3's robot BSVMs.
  const std::vector<TeammateConstraint>* teammate_constraints{nullptr};
  /// The task's speed limit gamma_1 [m/s]: with teammate_constraints and prune_teammate_planes,
  /// piece i's control points are boxed in its reach region (docs/dsht.md "Pruning in async
  /// RLSS") and the DSHT planes that cannot bind there are dropped; 0 = no pruning.
  double max_speed{0.0};
};

/// Reach region on which async RLSS prunes its DSHT planes (docs/dsht.md "Pruning in async
/// RLSS"), from the smallest.
enum class PruningRegion {
  kSegment,  ///< the segment's box grown by gamma_1 T_i
  kPath,     ///< the box of the path from p to the segment's end grown by gamma_1 T_i
  kNone,     ///< no pruning (prune_teammate_planes off): every plane, workspace bounds
};

/// One buffered constraint n.x + a <= -tightening on a piece: n.P_ij + a <= -tightening on
/// every control point j of piece i.
struct PieceConstraint {
  geometry::Hyperplane plane;  ///< buffered SVM (BSVM), the negative side is safe
  double tightening{0.0};      ///< [m], >= 0
  bool robot{false};           ///< robot-robot (true) or robot-obstacle (false)
  /// Signed distance of x to the plane (negative is safe).
  [[nodiscard]] double signedDistance(const Vector3& x) const { return plane.signedDistance(x); }
};

enum class ConstraintStatus {
  kReady,         ///< constraints generated
  kOverlap,       ///< R(p) overlaps a robot, or a sweep overlaps an obstacle (see message)
  kInvalidInput,  ///< path or state inconsistent with the task
};
[[nodiscard]] const char* toString(ConstraintStatus s);

/// Outcome of constraint generation (Alg. 3 lines 2-13).
struct ConstraintReport {
  ConstraintStatus status{ConstraintStatus::kInvalidInput};
  int robot_planes{0};     ///< robots within r~ (piece 1), or DSHT planes (every piece)
  /// DSHT planes dropped over all pieces because they cannot bind (prune_teammate_planes).
  int pruned_robot_planes{0};
  int obstacle_planes{0};  ///< obstacle planes over all pieces
  int candidate_boxes{0};  ///< map boxes returned by the broadphase
  int merged_boxes{0};     ///< boxes after merging, i.e. SVMs computed
  /// Obstacle reach used for the pieces whose sweep is R(p) [m]: o~, or the braking distance
  /// when obstacle_braking_reach is set and larger.
  double first_piece_obstacle_reach{0.0};
  std::string message;
  [[nodiscard]] bool ok() const { return status == ConstraintStatus::kReady; }
};

enum class OptimizationStatus {
  kSolved,              ///< solver optimal and every constraint verified on the control points
  kSolverFailed,        ///< the QP solver returned a non-optimal status
  kVerificationFailed,  ///< the solution violates a constraint beyond the feasibility tolerance
  kStopped,             ///< the stop condition fired before or during the solve
  kNoConstraints,       ///< solve() called without a successful setConstraints()
};
[[nodiscard]] const char* toString(OptimizationStatus s);

/// Outcome of one QP solve (Alg. 3 lines 14-21).
struct OptimizationResult {
  OptimizationStatus status{OptimizationStatus::kNoConstraints};
  qp::Status solver_status{qp::Status::kNumericalFailure};
  splines::PiecewiseBezier trajectory;  ///< world frame, local time from 0
  int variables{0};
  int rows{0};
  int iterations{0};
  double solve_seconds{0.0};
  /// Largest violation of a buffered plane or workspace bound over all control points [m]
  /// (robot planes excluded when they are soft).
  double max_violation{0.0};
  /// With soft robot planes: the largest intrusion of piece 1 beyond a teammate BSVM [m].
  double robot_plane_intrusion{0.0};
  /// Obstacle planes added by this solve because a piece's control-point hull reached an
  /// obstacle outside the planes' cover (obstacle_cover_check, docs/rlss.md "Obstacle cover").
  int added_obstacle_planes{0};
  /// QP solves this call took (1 + the re-solves after added planes).
  int solves{0};
  std::string message;
  [[nodiscard]] bool ok() const { return status == OptimizationStatus::kSolved; }
};

/// Separating plane between a robot region that starts at p (R(p), or the sweep of a segment
/// from p; `region` is its bounding box) and a static obstacle box (not in the text;
/// docs/rlss.md "Velocity-aware obstacle planes"). `svm` is their SVM. Any plane separating the
/// two is as safe as the SVM; this one asks the least braking of a robot at p with `velocity`.
/// The braking a plane asks is w^2 / (2 g), w > 0 being the speed towards the plane shifted by
/// `shape` and g the distance of p to it. When the SVM asks at most `max_braking` [m/s^2] it is
/// kept (Alg. 3); otherwise the candidate asking least among the SVM, the SVM snapped to the
/// obstacle (Sec. 6.3.4.1) and the axis-aligned planes through the obstacle faces that separate
/// `region` from the obstacle is returned. Returns the unshifted plane (obstacle on its
/// positive side).
[[nodiscard]] geometry::Hyperplane velocityAwareObstaclePlane(
    const geometry::Hyperplane& svm, const geometry::AlignedBox& shape,
    const geometry::AlignedBox& region, const Vector3& p, const Vector3& velocity,
    const geometry::AlignedBox& obstacle, double max_braking);

/// Orthonormal frame whose first column is the direction of `velocity` (x when it is zero):
/// the soft stop's acceleration box is aligned with it (docs/rlss.md "Fallbacks").
[[nodiscard]] Matrix3 brakingFrame(const Vector3& velocity);

/// Alg. 3 as a reusable object: setConstraints() computes the separating hyperplanes once, and
/// solve() builds and solves the QP for given durations, so that temporal rescaling re-solves
/// with cached hyperplanes (they do not depend on durations). Identity type.
class TrajectoryOptimizer {
 public:
  /// Uses bezier_degree, o~, r~, lambda, theta, p~, alpha, delta-t, tightening, the braking
  /// reserve and the QP settings of `config`; `continuity` is the task's c and
  /// `max_acceleration` its gamma_2 [m/s^2] (0 = none: no braking-reserve term). Throws
  /// std::invalid_argument when bezier_degree < 2 * continuity + 1.
  TrajectoryOptimizer(const RlssConfig& config, int continuity, double max_acceleration = 0.0);
  ~TrajectoryOptimizer();
  TrajectoryOptimizer(const TrajectoryOptimizer&) = delete;
  TrajectoryOptimizer& operator=(const TrajectoryOptimizer&) = delete;

  /// Alg. 3 lines 2-13: buffered workspace, BSVMs against robots within r~ of R(p) for piece 1,
  /// BSVMs between each sweep zeta_i and each obstacle within o~ for piece i.
  [[nodiscard]] ConstraintReport setConstraints(const OptimizationInput& input);
  /// Alg. 3 lines 14-21 for `durations` (one per piece, > 0): continuity, energy, deviation and
  /// preferred distance costs, solve, and exact continuity restoration (docs/rlss.md). With
  /// obstacle_cover_check, a solution whose piece i (hull of its control points, grown by the
  /// shape) reaches a map obstacle that has no plane on piece i gets that obstacle's BSVM for
  /// zeta_i and is solved again, up to kMaxCoverRounds times (the planes stay for later solves).
  /// The obstacle map of setConstraints() must outlive these calls.
  [[nodiscard]] OptimizationResult solve(const std::vector<double>& durations,
                                         const core::StopCondition& stop = core::StopCondition());
  static constexpr int kMaxCoverRounds = 3;
  /// Soft robot-robot planes for the following solves (until the next setConstraints()): each
  /// robot BSVM of piece 1 gets one slack sigma >= 0 on its rows, paid sigma^2 *
  /// kSoftPlaneWeight, and, when `max_acceleration` > 0, every acceleration control point of
  /// every piece is boxed in brakingFrame(start velocity) by kSoftBrakingShare (along) and
  /// kSoftLateralShare (across) times max_acceleration, widened to the start acceleration, so
  /// that the QP itself respects gamma_2 (convex hull). Only RLSS's last-resort fallback uses
  /// this (docs/rlss.md).
  void setSoftRobotPlanes(bool soft, double max_acceleration = 0.0) {
    soft_robot_planes_ = soft;
    soft_acceleration_box_ = soft ? max_acceleration : 0.0;
  }
  static constexpr double kSoftPlaneWeight = 1e6;
  /// Hard bound on piece 1's acceleration for the following solves (until the next
  /// setConstraints(); 0 = none): every acceleration control point of piece 1 lies in the
  /// polytope |a_e| <= kFirstPieceAxisShare g, |a_1| + |a_2| + |a_3| <= kFirstPieceSumShare g in
  /// brakingFrame(start velocity), g = max_acceleration, whose vertices lie in the g ball, so
  /// |f''| <= g on piece 1 (convex hull). With c >= 2 the polytope is scaled up to contain the
  /// start acceleration. RLSS's first-piece retry uses it (docs/rlss.md).
  void setFirstPieceAccelerationBound(double max_acceleration) {
    first_piece_bound_ = max_acceleration;
  }
  static constexpr double kFirstPieceAxisShare = 0.9;
  static constexpr double kFirstPieceSumShare = 1.335;  // 0.9^2 + 0.435^2 < 1
  /// Shares of max_acceleration of the soft stop's acceleration box along the start velocity
  /// and across it (their squares sum to <= 1).
  static constexpr double kSoftBrakingShare = 0.9;
  static constexpr double kSoftLateralShare = 0.3;

  /// Buffered constraints per piece of the last setConstraints().
  [[nodiscard]] const std::vector<std::vector<PieceConstraint>>& constraints() const {
    return planes_;
  }
  /// Control-point position bounds from the buffered workspace (world frame).
  [[nodiscard]] const geometry::AlignedBox& positionBounds() const { return bounds_; }
  /// Position bounds of the free control points of each piece: positionBounds(), or the
  /// smaller reach region on the pieces where DSHT planes were pruned.
  [[nodiscard]] const std::vector<geometry::AlignedBox>& pieceBounds() const {
    return piece_bounds_;
  }
  /// Region the teammate planes are pruned on now: kSegment after setConstraints() (kNone
  /// without pruning); a failed solve() widens it to kPath for the later solves.
  [[nodiscard]] PruningRegion pruningRegion() const { return pruning_region_; }
  /// Widenings of the reach region since the last setConstraints().
  [[nodiscard]] int pruningWidenings() const { return widenings_; }
  /// DSHT planes (buffered) dropped per piece of the last setConstraints(); solutions are
  /// still verified against them.
  [[nodiscard]] const std::vector<std::vector<PieceConstraint>>& prunedConstraints() const {
    return pruned_;
  }
  [[nodiscard]] std::size_t pieces() const { return planes_.size(); }
  /// Planes the cover check added since the last setConstraints() (over all solves).
  [[nodiscard]] int coverPlanes() const { return cover_planes_; }

 private:
  struct Qp;
  /// One QP for `durations`: the term builders below in order, the solve, extractAndVerify().
  OptimizationResult solveOnce(const std::vector<double>& durations,
                               const core::StopCondition& stop);
  // Term builders of solveOnce() (Alg. 3 lines 14-19 and the additions of docs/rlss.md).
  void addWorkspaceBounds(Qp& q) const;
  void addEnergyCost(Qp& q) const;
  void addEndpointCost(Qp& q) const;
  void addPreferredDistanceCost(Qp& q);
  void addBrakingReserve(Qp& q);
  void addCollisionRows(Qp& q);
  void addContinuityRows(Qp& q);
  void addSoftStopAccelerationBox(Qp& q);
  void addFirstPieceAccelerationBound(Qp& q);
  void addEndAtRest(Qp& q);
  /// -limits[e] <= directions[e].a <= limits[e] on every acceleration control point of `piece`.
  void boundAcceleration(Qp& q, std::size_t piece, const std::vector<Vector3>& directions,
                         const std::vector<double>& limits);
  /// sum_j weights_j n.P_1j - sigma <= rhs for a first-piece plane with slack variable `slack`.
  void addFirstPieceSlackRow(Qp& q, const Vector3& nrm, const Eigen::RowVectorXd& weights,
                             int slack, double rhs);
  /// Control points from the QP solution, exact continuity (restoreContinuity()), and the check
  /// of every hard plane and workspace bound on them; fills `result`'s trajectory and status.
  void extractAndVerify(const Qp& q, const VectorX& solution, OptimizationResult& result) const;
  /// Control point j of piece i is one of the c + 1 the state fixes.
  [[nodiscard]] bool stateFixed(std::size_t piece, int j) const;
  /// Async RLSS: every piece's DSHT planes (buffered), pruned on the kSegment reach regions
  /// when prune_teammate_planes is set and `max_speed` > 0 (docs/dsht.md "Pruning in async
  /// RLSS").
  void addTeammatePlanes(const std::vector<TeammateConstraint>& constraints, double max_speed,
                         ConstraintReport& report);
  /// Replaces the teammate planes, pruned planes and piece bounds of every piece by those of
  /// `region`; returns the planes dropped over all pieces.
  int applyTeammatePlanes(PruningRegion region);
  /// A state-fixed control point of piece 1 for these durations violates a teammate plane
  /// (kept or pruned) beyond the feasibility tolerance: no reach region makes the QP feasible.
  [[nodiscard]] bool fixedPointsViolatePlanes(const std::vector<double>& durations) const;
  /// solve() without the widening of the reach regions: the QP and the cover check rounds.
  OptimizationResult solveWithCover(const std::vector<double>& durations,
                                    const core::StopCondition& stop);
  /// Piece bounds of a control point (pieceBounds()), widened to contain a state-fixed one.
  [[nodiscard]] geometry::AlignedBox controlPointBounds(const Qp& q, std::size_t piece,
                                                        int j) const;
  /// Planes of piece 1: the teammate ones, and the obstacle ones too when `with_obstacles`.
  [[nodiscard]] int firstPiecePlanes(bool with_obstacles) const;
  /// Robot planes of every piece (one soft slack each when soft_robot_planes_; async RLSS puts
  /// its DSHT planes on every piece, synchronous RLSS only on the first).
  [[nodiscard]] int robotPlanes() const;
  [[nodiscard]] bool brakingReserveOn() const;
  [[nodiscard]] bool oneSidedPreference() const;
  /// Adds the BSVM of every map obstacle that piece i of `trajectory` may reach but that has no
  /// plane on piece i; returns how many were added, or -1 when a sweep overlaps one.
  int coverEscapes(const splines::PiecewiseBezier& trajectory);
  /// Appends the SVM `plane` (margin `margin` to obstacle `box`) to piece `piece`, shifted by
  /// the shape and tightened by min(tightening, margin / 4), and records the box as covered.
  void addObstaclePlane(std::size_t piece, const geometry::Hyperplane& plane, double margin,
                        const geometry::AlignedBox& box);
  /// The plane of Alg. 3 for obstacle `box` on piece `piece` (whose sweep has the bounding box
  /// `region`): `svm`, or for a piece starting at p with velocity_aware_obstacle_planes,
  /// velocityAwareObstaclePlane().
  geometry::Hyperplane obstaclePlane(std::size_t piece, const geometry::Hyperplane& svm,
                                     const geometry::AlignedBox& box,
                                     const geometry::AlignedBox& region) const;
  void restoreContinuity(const std::vector<double>& durations, std::vector<Points>& pieces) const;
  /// The control points P_0..P_c of piece 1 that the state fixes for duration T1.
  [[nodiscard]] Points startControlPoints(double first_duration) const;

  RlssConfig config_;
  int continuity_;
  double braking_deceleration_;
  std::vector<double> braking_knots_;
  std::unique_ptr<qp::Solver> solver_;
  bool ready_{false};
  bool end_at_rest_{false};
  bool soft_robot_planes_{false};
  double soft_acceleration_box_{0.0};
  double first_piece_bound_{0.0};
  Points endpoints_;
  std::vector<double> path_durations_;
  std::vector<Vector3> state_;
  geometry::AlignedBox bounds_;
  std::vector<geometry::AlignedBox> piece_bounds_;
  std::vector<std::vector<PieceConstraint>> planes_;
  std::vector<std::vector<PieceConstraint>> pruned_;
  /// Obstacle boxes (after merging) that have a plane on piece i, for the cover check.
  std::vector<std::vector<geometry::AlignedBox>> covered_;
  const map::ObstacleMap* obstacles_{nullptr};
  int cover_planes_{0};
  geometry::AlignedBox shape_;
  // Scratch reused between calls.
  std::vector<geometry::AlignedBox> boxes_;
  std::vector<map::ObstacleBox> query_;
  std::vector<geometry::Hyperplane> shifted_;
  double max_speed_{0.0};
  PruningRegion pruning_region_{PruningRegion::kNone};
  int widenings_{0};
  PlanePruning pruning_;
  std::vector<int> row_index_;
  std::vector<double> row_coeff_;
};

}  // namespace mrnav::planning::rlss
