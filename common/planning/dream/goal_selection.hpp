#pragma once
/// Goal selection of DREAM (Sec. 6.3.2, Fig. 6.2).

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"
#include "splines/piecewise_bezier.hpp"

#include <vector>

namespace mrnav::planning::dream {

struct GoalSelection {
  Vector3 goal{Vector3::Zero()};  ///< g = d(T')
  double goal_time{0.0};          ///< T' [s], absolute time on d(t)
  double closest_time{0.0};       ///< T~: the time of the point of d(t) closest to p [s]
  /// False when no sample of [min(T~ + tau, T), T] is free and T' = T was taken anyway (the
  /// text assumes d(T) is free).
  bool free{true};
};

/// Sec. 6.3.2: T~ is the sample of d(t) (every `step` seconds, both ends included, the earliest
/// on ties) closest to `position`; T' is the first sample t >= min(T~ + tau, T), again every
/// `step` with T itself included, at which R0 + d(t) meets no obstacle of `obstacles` (null =
/// none) whose existence probability is at least `p_min` (closed sets: touching counts). d(t) is
/// in absolute time on [0, T]. Throws std::invalid_argument for an empty `desired` or a
/// non-positive step.
[[nodiscard]] GoalSelection selectGoal(const splines::PiecewiseBezier& desired,
                                       const geometry::AlignedBox& shape,
                                       const map::ObstacleMap* obstacles, const Vector3& position,
                                       double tau, double p_min, double step,
                                       std::vector<map::ObstacleBox>& scratch);

}  // namespace mrnav::planning::dream
