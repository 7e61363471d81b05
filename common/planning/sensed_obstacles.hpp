#pragma once
/// How a robot's sensed dynamic obstacles reach its planner (Sec. 6.4.3: each planner senses them
/// its own way, PlannerEntry::dynamic_obstacles). The one conversion the batch lab
/// (sim/lab/obstacle_world) and the medium_horizon_planner service both use.

#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/aligned_box.hpp"
#include "planning/planner.hpp"
#include "planning/registry.hpp"

namespace mrnav::planning {

/// One dynamic obstacle as the robot senses it at one instant.
struct SensedObstacleState {
  std::uint32_t id{0};
  geometry::AlignedBox shape;         ///< R0 at the origin [m], world axes
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
};

/// The behaviour hypotheses the robot holds for obstacle `id` (empty = none).
using BehaviorLookup = std::function<std::vector<BehaviorHypothesis>(std::uint32_t id)>;

/// Appends `sensed` to `snapshot` as `input` says: kPredicted appends Snapshot::dynamic_obstacles
/// with the hypotheses of `behaviors` (an obstacle without hypotheses is appended with none, as
/// before its history holds two observations; DREAM then has no model to avoid), kCurrentState
/// appends them with no hypotheses, kAsRobots appends Snapshot::robots at the sensed positions
/// with ids kDynamicObstacleRobotIdBase + id. `behaviors` is called only for kPredicted and may be
/// empty otherwise.
void addSensedObstacles(DynamicObstacleInput input, const std::vector<SensedObstacleState>& sensed,
                        const BehaviorLookup& behaviors, Snapshot& snapshot);

}  // namespace mrnav::planning
