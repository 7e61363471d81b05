#include "prediction/behavior_models.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mrnav::prediction {
namespace {

constexpr double kDegenerate = 1e-9;

void requireSpeed(double speed, const char* what) {
  if (!std::isfinite(speed) || speed < 0.0) {
    throw std::invalid_argument(std::string(what) + ": speed must be finite and >= 0, got " + std::to_string(speed));
  }
}

void requireFinite(const Vector3& v, const char* what) {
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string(what) + ": non-finite vector");
  }
}

}  // namespace

GoalAttractiveMovement::GoalAttractiveMovement(const Vector3& goal, double speed) : goal_(goal), speed_(speed) {
  requireFinite(goal, "GoalAttractiveMovement");
  requireSpeed(speed, "GoalAttractiveMovement");
}

Vector3 GoalAttractiveMovement::desiredVelocity(const Vector3& position) const {
  const Vector3 to_goal = goal_ - position;
  const double distance = to_goal.norm();
  return distance < kDegenerate ? Vector3::Zero() : Vector3(to_goal / distance * speed_);
}

ConstantVelocityMovement::ConstantVelocityMovement(const Vector3& velocity) : velocity_(velocity) {
  requireFinite(velocity, "ConstantVelocityMovement");
}

Vector3 ConstantVelocityMovement::desiredVelocity(const Vector3& /*position*/) const { return velocity_; }

RotatingMovement::RotatingMovement(const Vector3& center, double speed) : center_(center), speed_(speed) {
  requireFinite(center, "RotatingMovement");
  requireSpeed(speed, "RotatingMovement");
}

Vector3 RotatingMovement::desiredVelocity(const Vector3& position) const {
  const Vector3 r = Vector3::UnitZ().cross(position - center_);
  const double norm = r.norm();
  return norm < kDegenerate ? Vector3::Zero() : Vector3(r / norm * speed_);
}

RepulsiveInteraction::RepulsiveInteraction(double strength) : strength_(strength) {
  if (!std::isfinite(strength)) {
    throw std::invalid_argument("RepulsiveInteraction: strength must be finite, got " +
                                std::to_string(strength));
  }
}

Vector3 RepulsiveInteraction::velocity(const Vector3& obstacle_position, const Vector3& desired_velocity,
                                       const Vector3& robot_position, const Vector3& /*robot_velocity*/) const {
  const Vector3 away = obstacle_position - robot_position;
  const double distance = away.norm();
  if (distance < kDegenerate) {
    return desired_velocity;
  }
  return desired_velocity + away * (strength_ / (distance * distance * distance));
}

Vector3 interactWithRobots(const planning::MovementModel& movement, const planning::InteractionModel* interaction,
                           const Vector3& obstacle_position, const Points& robot_positions,
                           const Points& robot_velocities) {
  if (robot_positions.size() != robot_velocities.size()) {
    throw std::invalid_argument("interactWithRobots: " + std::to_string(robot_positions.size()) + " positions but " +
                                std::to_string(robot_velocities.size()) + " velocities");
  }
  const Vector3 desired = movement.desiredVelocity(obstacle_position);
  if (interaction == nullptr || robot_positions.empty()) {
    return desired;
  }
  Vector3 sum = Vector3::Zero();
  for (std::size_t r = 0; r < robot_positions.size(); ++r) {
    sum += interaction->velocity(obstacle_position, desired, robot_positions[r], robot_velocities[r]);
  }
  return sum / static_cast<double>(robot_positions.size());
}

}  // namespace mrnav::prediction
