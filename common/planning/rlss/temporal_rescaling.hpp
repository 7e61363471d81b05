#pragma once
/// Temporal rescaling of RLSS (Sec. 4.5.4): check the dynamic limits and re-solve the QP with
/// every duration multiplied by a constant factor until they hold or the budget is spent.

#include "core/stop_condition.hpp"
#include "planning/rlss/rlss_config.hpp"
#include "planning/rlss/trajectory_optimization.hpp"
#include "splines/piecewise_bezier.hpp"

#include <string>
#include <vector>

namespace mrnav::planning::rlss {

/// Relative slack of the dynamic-limit check (rounding in the derivative control points).
inline constexpr double kDynamicLimitTolerance = 1e-9;
/// Deepest de Casteljau subdivision of the dynamic-limit check; undecided parts count as
/// violations.
inline constexpr int kMaxSubdivisionDepth = 24;

/// Result of checking |f^(k)| <= gamma_k for k = 1..K.
struct DynamicLimitCheck {
  bool ok{true};
  /// Per piece: true when that piece exceeds (or cannot be proven within) a limit.
  std::vector<bool> piece_violates;
  int worst_derivative{0};  ///< k of the largest ratio (0: none)
  /// Largest ratio over pieces and k: for a violating piece |f^(k)(t)| / gamma_k at a point where
  /// the limit is exceeded (or the undecided bound), otherwise the proven upper bound.
  double worst_ratio{0.0};
  /// Per derivative k (index k - 1): the largest ratio over pieces, as for worst_ratio.
  std::vector<double> ratio_per_derivative;
};

/// Checks |f^(k)(t)| <= gamma_k for all t exactly up to kDynamicLimitTolerance: the convex hull
/// bound of each derivative curve's control points (Sec. 3.3.1) decides a part when it is below
/// the limit, a control point at a part's end (a curve value) decides a violation, and undecided
/// parts are split by de Casteljau at their midpoint (the hull bound converges to the maximum).
/// `max_derivative[k - 1]` is gamma_k (> 0). With ValidityCheck::kSampled, |f^(k)(t)| is only
/// evaluated at t = 0, kValiditySamplePeriod, 2 kValiditySamplePeriod, ... and at the end of
/// each piece (the public RLSS code's check, which can miss a violation between samples); the
/// ratios are then the sampled maxima.
[[nodiscard]] DynamicLimitCheck checkDynamicLimits(const splines::PiecewiseBezier& trajectory,
                                                   const std::vector<double>& max_derivative,
                                                   ValidityCheck mode = ValidityCheck::kExact);

enum class RescalingStatus {
  kFeasible,            ///< limits hold (possibly after rescalings)
  kBudgetSpent,         ///< max_rescalings applied, limits still violated
  kOptimizationFailed,  ///< a re-solve failed
  kStopped,             ///< the stop condition fired
};
[[nodiscard]] const char* toString(RescalingStatus s);

struct RescalingResult {
  RescalingStatus status{RescalingStatus::kFeasible};
  splines::PiecewiseBezier trajectory;  ///< the last trajectory (valid only when kFeasible)
  std::vector<double> durations;        ///< durations of `trajectory`
  int rescalings{0};
  DynamicLimitCheck check;        ///< of `trajectory`
  OptimizationResult last_solve;  ///< diagnostics of the last re-solve (if any)
  /// Wall time of the first solve [s] (rescaleWithFirstPieceBound only, which solves first).
  double first_solve_seconds{0.0};
  std::string message;
  [[nodiscard]] bool ok() const { return status == RescalingStatus::kFeasible; }
};

/// Sec. 4.5.4: while `initial` violates the limits and fewer than max_rescalings were applied,
/// multiplies the durations of the pieces chosen by rescaling_mode by rescaling_factor and
/// re-solves with the cached hyperplanes of `optimizer`. `initial` is the solution of
/// `optimizer` for `durations`.
[[nodiscard]] RescalingResult rescaleUntilFeasible(TrajectoryOptimizer& optimizer,
                                                   const splines::PiecewiseBezier& initial,
                                                   const std::vector<double>& durations,
                                                   const std::vector<double>& max_derivative,
                                                   const RlssConfig& config,
                                                   const core::StopCondition& stop);

/// `durations` with the pieces from index `from` on multiplied by `factor` k times, step by
/// step as the temporal rescaling does (so that the results agree bit for bit).
[[nodiscard]] std::vector<double> stretchDurations(std::vector<double> durations, double factor,
                                                   int k, std::size_t from = 0);

/// Rescaling with piece 1's acceleration bounded in the QP (not in the text; docs/rlss.md
/// "First-piece acceleration bound"): TrajectoryOptimizer::setFirstPieceAccelerationBound(
/// gamma_2), then solves for `durations` x rescaling_factor^k, every piece stretched, first with
/// k = first_k, then k = max_rescalings; when that meets the limits, bisection between the two
/// returns the smallest k found to meet them, otherwise, with retry_keeping_first_piece, the
/// same search over k = 1..max_rescalings with T1 kept. A solve that fails (the bound can make a
/// piece 1 infeasible that would only break gamma_2) counts as not meeting the limits.
/// kOptimizationFailed when no solve succeeded, kBudgetSpent when solves
/// succeeded but none met the limits. Needs gamma_2 in `max_derivative`; the bound is removed
/// again before returning.
[[nodiscard]] RescalingResult rescaleWithFirstPieceBound(TrajectoryOptimizer& optimizer,
                                                         const std::vector<double>& durations,
                                                         const std::vector<double>& max_derivative,
                                                         const RlssConfig& config,
                                                         const core::StopCondition& stop,
                                                         int first_k = 0);

}  // namespace mrnav::planning::rlss
