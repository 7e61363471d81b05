#pragma once
/// Shortest collision-free paths on a uniform grid over a static map: the long-horizon
/// desired trajectories of Sec. 4.6.3 ("shortest path on the prior map") and App. C.4.

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"

#include <optional>

namespace mrnav::map {
class ObstacleMap;
}

namespace mrnav::search {

struct GridPathQuery {
  Vector3 start{Vector3::Zero()};
  Vector3 goal{Vector3::Zero()};
  /// Robot shape at the origin; a grid edge is valid when the shape swept along it is free.
  geometry::AlignedBox shape{geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2))};
  /// The shape must stay inside this box.
  geometry::AlignedBox workspace{Vector3(-25, -25, 0), Vector3(25, 25, 5)};
  /// Grid step [m] > 0; the grid is aligned to `start`.
  double step{0.5};
};

/// A* on the 26-connected grid aligned to the start (floor-based indexing); returns the
/// waypoints from start to goal (goal appended exactly when the last cell reaches it
/// collision-free), or nullopt when no path exists or `stop` fires.
[[nodiscard]] std::optional<Points> shortestGridPath(const map::ObstacleMap& obstacles,
                                                     const GridPathQuery& query,
                                                     const core::StopCondition& stop = core::StopCondition());

/// Whether `shape` (at the origin) translated along the segment a -> b touches no obstacle
/// (closed sets: touching collides); exact for boxes, the workspace is not checked.
[[nodiscard]] bool sweepFree(const map::ObstacleMap& obstacles, const geometry::AlignedBox& shape,
                             const Vector3& a, const Vector3& b);

}  // namespace mrnav::search
