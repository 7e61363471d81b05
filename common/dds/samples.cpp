#include "dds/samples.hpp"

namespace mrnav::dds {

const char* toString(TimeSource s) {
  switch (s) {
    case TimeSource::kSim:
      return "sim";
    case TimeSource::kWall:
      return "wall";
  }
  return "?";
}

const char* toString(MovementModelKind k) {
  switch (k) {
    case MovementModelKind::kGoalAttractive:
      return "goal_attractive";
    case MovementModelKind::kConstantVelocity:
      return "constant_velocity";
    case MovementModelKind::kRotating:
      return "rotating";
  }
  return "?";
}

const char* toString(InteractionModelKind k) {
  switch (k) {
    case InteractionModelKind::kNone:
      return "none";
    case InteractionModelKind::kRepulsive:
      return "repulsive";
  }
  return "?";
}

const char* toString(CollisionKind k) {
  switch (k) {
    case CollisionKind::kStaticObstacle:
      return "static_obstacle";
    case CollisionKind::kDynamicObstacle:
      return "dynamic_obstacle";
    case CollisionKind::kTeammate:
      return "teammate";
    case CollisionKind::kWorkspace:
      return "workspace";
  }
  return "?";
}

const char* toString(LifecycleState s) {
  switch (s) {
    case LifecycleState::kStarting:
      return "starting";
    case LifecycleState::kConfigured:
      return "configured";
    case LifecycleState::kRunning:
      return "running";
    case LifecycleState::kStopping:
      return "stopping";
    case LifecycleState::kStopped:
      return "stopped";
    case LifecycleState::kFailed:
      return "failed";
  }
  return "?";
}

}  // namespace mrnav::dds
