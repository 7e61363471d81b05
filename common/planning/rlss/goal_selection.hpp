#pragma once
/// Goal selection of RLSS (Sec. 4.5.1, Alg. 1, eq. 4.9).

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"
#include "planning/rlss/rlss_config.hpp"
#include "splines/piecewise_bezier.hpp"

#include <optional>
#include <vector>

namespace mrnav::planning::rlss {

/// Inputs of Alg. 1 (sensed robots S, obstacles O, position p, timestamp T~) and the task inputs
/// it uses (R, d(t), W). The references must outlive the call.
struct GoalSelectionInput {
  const splines::PiecewiseBezier* desired{nullptr};          ///< d(t) on [0, T], absolute time
  geometry::AlignedBox shape;                                ///< R0
  geometry::AlignedBox workspace;                            ///< W
  const std::vector<geometry::AlignedBox>* robots{nullptr};  ///< S (may be null)
  const map::ObstacleMap* obstacles{nullptr};                ///< O (may be null)
  Vector3 position{Vector3::Zero()};                         ///< p
  double time{0.0};                                          ///< T~ [s]
  /// The robot's progress time along d(t) (GoalTimeReference::kProgress, see trackProgress());
  /// empty = the text: the horizon is measured from T~.
  std::optional<double> progress_time;
};

struct GoalSelectionResult {
  Vector3 goal{Vector3::Zero()};  ///< g
  double goal_time{0.0};          ///< T' [s], the timestamp of g on d(t)
  /// Absolute time by which g should be reached (Alg. 2's T'): T' itself when the horizon is
  /// measured from T~, T~ + (T' - origin) when it is measured from a progress time `origin`.
  double reach_time{0.0};
  bool on_desired{false};         ///< false when (4.9) is infeasible and (p, T~) is returned
  int evaluations{0};             ///< candidate timestamps tested
};

/// Workspace axes with at most this much room for the robot [m] are planar axes (see
/// clearOfObjects()).
inline constexpr double kThinAxis = 1e-6;

/// True when R(x) = R0 + x is at least `distance` away from every robot and obstacle box and from
/// the boundary of W while inside W (the constraint of eq. 4.9), with exact Euclidean box
/// distances; workspace faces along thin axes (room <= kThinAxis) only require containment.
/// `scratch` holds map query results.
[[nodiscard]] bool clearOfObjects(const GoalSelectionInput& input, const Vector3& x,
                                  double distance, std::vector<map::ObstacleBox>& scratch);

/// Alg. 1: solves eq. 4.9 by linear search over t in [0, T] outward from clamp(target, 0, T)
/// with steps of goal_search_time_step (later times first on ties), and returns (d(T'), T'), or
/// (p, T~) when no timestamp is safe. target is T~ + tau (the text) or, when progress_time is
/// set, origin + tau with origin = min(progress_time, T~). Throws std::invalid_argument when
/// `desired` is null/empty.
[[nodiscard]] GoalSelectionResult selectGoal(const GoalSelectionInput& input,
                                             const RlssConfig& config,
                                             std::vector<map::ObstacleBox>& scratch);

/// A sample of d(t) hidden from p also rules out the samples this close in time [s]
/// (trackProgress()).
inline constexpr double kProgressSightSpacing = 0.25;

/// True when the segment a -> b meets no box of `obstacles` (null: no obstacles); queried in
/// chunks of at most 1 m so the broadphase stays small.
[[nodiscard]] bool inSight(const map::ObstacleMap* obstacles, const Vector3& a, const Vector3& b,
                           std::vector<map::ObstacleBox>& scratch);

/// Progress time of a robot at p along d(t) (GoalTimeReference::kProgress): the t in
/// [from, min(T, from + window)], sampled every `step` with both ends included, whose d(t) is
/// closest to p (the earliest on ties) among the points p sees past `obstacles` (so progress
/// does not jump to a later stretch of d(t) behind a wall); `from` when none is in sight. A
/// hidden sample rules out its neighbours within kProgressSightSpacing. Monotone when fed its
/// previous result. Throws std::invalid_argument for an empty `desired` or a non-positive step.
[[nodiscard]] double trackProgress(const splines::PiecewiseBezier& desired, double from,
                                   double window, double step, const Vector3& p,
                                   const map::ObstacleMap* obstacles,
                                   std::vector<map::ObstacleBox>& scratch);

/// True when d(t) for t in [from, to] (clamped to [0, T]) meets no box of `obstacles`, tested as
/// the polyline through samples kProgressSightSpacing apart (both ends included) with inSight().
/// RLSS uses it to take the progress goal only where d(t) ahead of the robot is open, i.e. where
/// following d(t) is a route (docs/rlss.md "Goal time reference"). Throws std::invalid_argument
/// for an empty `desired`.
[[nodiscard]] bool desiredStretchFree(const splines::PiecewiseBezier& desired, double from,
                                      double to, const map::ObstacleMap* obstacles,
                                      std::vector<map::ObstacleBox>& scratch);

}  // namespace mrnav::planning::rlss
