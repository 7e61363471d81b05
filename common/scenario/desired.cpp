#include "scenario/desired.hpp"

#include <stdexcept>

#include "map/obstacle_map.hpp"
#include "search/grid_path.hpp"

namespace mrnav::scenario {

splines::PiecewiseBezier polylineTrajectory(const Points& waypoints, double speed) {
  if (waypoints.empty()) {
    throw std::invalid_argument("polylineTrajectory: needs at least one waypoint");
  }
  if (!(speed > 0.0)) {
    throw std::invalid_argument("polylineTrajectory: speed must be > 0");
  }
  constexpr double kMinLength = 1e-9;
  std::vector<splines::Bezier> pieces;
  Vector3 from = waypoints.front();
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double length = (waypoints[i] - from).norm();
    if (length < kMinLength) {
      continue;
    }
    pieces.emplace_back(Points{from, waypoints[i]}, length / speed);
    from = waypoints[i];
  }
  if (pieces.empty()) {
    pieces.emplace_back(Points{waypoints.front()}, kHoldDuration);
  }
  return splines::PiecewiseBezier(std::move(pieces));
}

Points shortcutPath(const map::ObstacleMap& obstacles, const geometry::AlignedBox& shape,
                    const Points& path) {
  if (path.size() <= 2) {
    return path;
  }
  Points result{path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size()) {
    std::size_t to = path.size() - 1;
    while (to > from + 1 && !search::sweepFree(obstacles, shape, path[from], path[to])) {
      --to;
    }
    result.push_back(path[to]);
    from = to;
  }
  return result;
}

DesiredPath desiredPath(const map::ObstacleMap& prior, const Vector3& start, const Vector3& goal,
                        const geometry::AlignedBox& shape, const geometry::AlignedBox& workspace,
                        const DesiredConfig& config, double speed) {
  DesiredPath result;
  result.waypoints = Points{start, goal};
  if (config.kind == DesiredKind::kShortestPath) {
    const geometry::AlignedBox search_shape = shape.inflated(config.clearance);
    if (!search::sweepFree(prior, search_shape, start, goal)) {
      search::GridPathQuery query;
      query.start = start;
      query.goal = goal;
      query.shape = search_shape;
      query.workspace = workspace;
      query.step = config.grid_step;
      std::optional<Points> path = search::shortestGridPath(prior, query);
      if (path) {
        result.waypoints = config.shortcut ? shortcutPath(prior, search_shape, *path) : *path;
      } else {
        result.fallback = true;
      }
    }
  }
  result.trajectory = polylineTrajectory(result.waypoints, speed);
  return result;
}

}  // namespace mrnav::scenario
