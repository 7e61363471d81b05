#pragma once
/// Trajectory optimisation of DREAM (Sec. 6.3.4, App. B): a QP over the control points of one
/// Bezier piece per segment of the discrete path, with snapped-and-shifted SVM constraints for
/// every avoided static obstacle and dynamic behaviour model (generated closest first, skipping
/// regions the planes already exclude), DSHT planes until T_team, continuity, per-axis dynamic
/// limits gamma_k / sqrt(3), and energy, position-matching and velocity-matching costs.

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "map/obstacle_map.hpp"
#include "planning/dream/discrete_search.hpp"
#include "planning/dream/dream_config.hpp"
#include "planning/planner.hpp"
#include "planning/teammate_plane_pruning.hpp"
#include "qp/qp.hpp"
#include "splines/piecewise_bezier.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mrnav::planning::dream {

/// Inputs of Sec. 6.3.4; the references must outlive the call.
struct OptimizationInput {
  const std::vector<PathState>* path{nullptr};       ///< x1..xN (ROTATE states removed)
  const std::vector<BehaviorModel>* models{nullptr};  ///< DreamSearch::models()
  const map::ObstacleMap* obstacles{nullptr};
  const std::vector<DynamicObstacle>* dynamic{nullptr};
  const std::vector<TeammateConstraint>* teammates{nullptr};
  /// Current state: state[k] is the k-th derivative, k = 0..c.
  std::vector<Vector3> state;
  geometry::AlignedBox shape;      ///< R0
  geometry::AlignedBox positions;  ///< box every control point stays in (the workspace)
  /// gamma_k for k = 1..K (index k - 1) [m/s^k].
  std::vector<double> max_derivative;
  double teammate_horizon{1.0};  ///< T_team [s]
};

/// One constraint n.P + a <= 0 on every control point P of a piece.
struct PieceConstraint {
  geometry::Hyperplane plane;  ///< shifted by R0 and tightened
  enum class Source { kStatic, kDynamic, kTeammate } source{Source::kStatic};
};

enum class OptimizationStatus {
  kSolved,              ///< optimal, and every constraint holds on the control points
  kInvalidInput,        ///< path too short or inconsistent with the state
  kSeparationFailed,    ///< a region the path avoids could not be separated (a search bug)
  kSolverFailed,        ///< the QP solver returned a non-optimal status
  kVerificationFailed,  ///< the solution violates a constraint beyond the tolerance
  kStopped,             ///< the stop condition fired
};
[[nodiscard]] const char* toString(OptimizationStatus s);

struct OptimizationResult {
  OptimizationStatus status{OptimizationStatus::kInvalidInput};
  qp::Status solver_status{qp::Status::kNumericalFailure};
  splines::PiecewiseBezier trajectory;  ///< local time from 0
  /// Constraints per piece (App. B's H_l after generation), the QP's rows.
  std::vector<std::vector<PieceConstraint>> constraints;
  /// DSHT planes of each piece that teammate plane pruning dropped (prunePlanes(): every point of
  /// the piece's box satisfying the kept planes satisfies them); verified, not rows.
  std::vector<std::vector<PieceConstraint>> pruned;
  /// Box of each piece's free control points: the workspace box, or the pruning region where a
  /// plane was dropped.
  std::vector<geometry::AlignedBox> piece_bounds;
  int static_planes{0};
  int dynamic_planes{0};
  int teammate_planes{0};  ///< DSHT planes of all pieces, kept and pruned
  int pruned_teammate_planes{0};
  /// The segment regions failed and the pieces were pruned again on the path regions.
  bool widened{false};
  /// Regions (static boxes and dynamic sweeps) the ordered generation skipped because earlier
  /// planes already excluded them.
  int skipped_regions{0};
  int variables{0};
  int rows{0};
  /// The primary solver failed and the fallback solver's result was used (qp_fallback).
  bool fallback_solve{false};
  double max_violation{0.0};
  std::string message;
  [[nodiscard]] bool ok() const { return status == OptimizationStatus::kSolved; }
};

/// Sec. 6.3.4 as a reusable object (keeps the solver and scratch). Identity type.
class TrajectoryOptimizer {
 public:
  /// Uses bezier_degree, the weights, the tightening and the QP settings of `config`;
  /// `continuity` is the task's c. Throws std::invalid_argument when bezier_degree < 2c + 1.
  TrajectoryOptimizer(const DreamConfig& config, int continuity);
  ~TrajectoryOptimizer();
  TrajectoryOptimizer(const TrajectoryOptimizer&) = delete;
  TrajectoryOptimizer& operator=(const TrajectoryOptimizer&) = delete;

  /// Generates the constraints (App. B), builds and solves the QP and verifies the solution.
  /// With prune_teammate_planes, the DSHT planes of each piece are pruned on the segment
  /// region, and on the path region when that solve fails (docs/dream.md "Teammate plane
  /// pruning").
  [[nodiscard]] OptimizationResult optimize(const OptimizationInput& input,
                                            const core::StopCondition& stop);

  /// Where a piece's DSHT planes are pruned: kNone keeps them all; kSegment on the box of the
  /// piece's segment grown by gamma_1 / sqrt(3) times its duration; kPath on the box of the path
  /// up to the piece's end, grown alike. Both within the workspace box.
  enum class PruningRegion { kNone, kSegment, kPath };

 private:
  OptimizationResult optimizeOn(const OptimizationInput& input, const core::StopCondition& stop,
                                PruningRegion region);
  /// App. B for piece l: H_l starts with the DSHT planes (l within T_team) the path does not
  /// violate (pruned on `pruning`); the avoided regions are added closest first unless a plane of
  /// H_l, pruned ones included, excludes them.
  bool generateConstraints(const OptimizationInput& input, std::size_t piece,
                           PruningRegion pruning, OptimizationResult& result);

  DreamConfig config_;
  int continuity_;
  std::unique_ptr<qp::Solver> solver_;
  std::unique_ptr<qp::Solver> fallback_;  ///< null without qp_fallback
  PlanePruning pruning_;                  ///< scratch of prunePlanes()
  std::vector<geometry::Hyperplane> team_planes_;  ///< scratch: one piece's shifted DSHT planes
};

}  // namespace mrnav::planning::dream
