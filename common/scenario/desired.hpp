#pragma once
/// Desired trajectories d(t) (Sec. 4.6.3.3): straight segments or single-agent shortest paths on
/// the prior map, timed by a nominal speed.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "scenario/scenario.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::map {
class ObstacleMap;
}

namespace mrnav::scenario {

/// Held duration [s] of the trajectory of a path that is a single point.
inline constexpr double kHoldDuration = 1.0;

/// Degree-1 Bezier pieces through `waypoints`, each lasting its length / `speed` (> 0); pieces
/// shorter than 1e-9 m are skipped; a single point (or all coincident) gives one degree-0 piece
/// of kHoldDuration. Throws std::invalid_argument for no waypoints or a non-positive speed.
[[nodiscard]] splines::PiecewiseBezier polylineTrajectory(const Points& waypoints, double speed);

/// Greedy shortcutting: from each kept waypoint jump to the farthest later waypoint whose
/// straight sweep of `shape` is obstacle free; the end points are kept.
[[nodiscard]] Points shortcutPath(const map::ObstacleMap& obstacles,
                                  const geometry::AlignedBox& shape, const Points& path);

/// A desired trajectory and the path it was timed from.
struct DesiredPath {
  Points waypoints;                     ///< start, intermediate grid points, goal
  splines::PiecewiseBezier trajectory;  ///< polylineTrajectory(waypoints, speed)
  /// kShortestPath found no path on the prior map, so the straight segment was used.
  bool fallback{false};
};

/// The desired trajectory of one robot. kStraight: the segment start -> goal. kShortestPath:
/// the segment when its sweep is obstacle free on `prior` (so an empty prior map gives straight
/// lines, Sec. 4.6.3.3), otherwise search::shortestGridPath with `config.grid_step` and the shape
/// inflated by `config.clearance` (optionally shortcut), and the segment as a flagged fallback
/// when no path exists. Durations follow `speed` [m/s] > 0.
[[nodiscard]] DesiredPath desiredPath(const map::ObstacleMap& prior, const Vector3& start,
                                      const Vector3& goal, const geometry::AlignedBox& shape,
                                      const geometry::AlignedBox& workspace,
                                      const DesiredConfig& config, double speed);

}  // namespace mrnav::scenario
