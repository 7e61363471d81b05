#include "planning/sensed_obstacles.hpp"

#include <utility>

namespace mrnav::planning {

void addSensedObstacles(DynamicObstacleInput input, const std::vector<SensedObstacleState>& sensed,
                        const BehaviorLookup& behaviors, Snapshot& snapshot) {
  for (const SensedObstacleState& s : sensed) {
    if (input == DynamicObstacleInput::kAsRobots) {
      snapshot.robots.push_back(
          SensedRobot{RobotId{kDynamicObstacleRobotIdBase + s.id}, s.shape.translated(s.position), s.position});
      continue;
    }
    DynamicObstacle o;
    o.id = s.id;
    o.shape = s.shape;
    o.position = s.position;
    o.velocity = s.velocity;
    if (input == DynamicObstacleInput::kPredicted && behaviors) {
      o.behaviors = behaviors(s.id);
    }
    snapshot.dynamic_obstacles.push_back(std::move(o));
  }
}

}  // namespace mrnav::planning
