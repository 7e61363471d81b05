#pragma once
/// The movement and interaction models of dynamic obstacles of Sec. 6.4.1.2 (Fig. 6.5), as
/// implementations of planning::MovementModel / planning::InteractionModel. The simulated
/// obstacles (sim/dynamics) execute them; behaviour predictors hypothesise them. docs/physics.md
/// ("Dynamic obstacles") states the choices where the text leaves freedom.

#include "core/types.hpp"
#include "planning/planner.hpp"

namespace mrnav::prediction {

/// Goal attractive movement M_g(p | g, s) = (g - p) / |g - p| s (Fig. 6.5a). At the goal
/// (|g - p| < 1e-9 m) the desired velocity is zero.
class GoalAttractiveMovement final : public planning::MovementModel {
 public:
  /// `speed` [m/s] >= 0 (throws std::invalid_argument otherwise or for non-finite input).
  GoalAttractiveMovement(const Vector3& goal, double speed);
  [[nodiscard]] Vector3 desiredVelocity(const Vector3& position) const override;
  [[nodiscard]] const Vector3& goal() const { return goal_; }
  [[nodiscard]] double speed() const { return speed_; }

 private:
  Vector3 goal_;
  double speed_;
};

/// Constant velocity movement M_c(p | v) = v (Fig. 6.5b).
class ConstantVelocityMovement final : public planning::MovementModel {
 public:
  /// Throws std::invalid_argument for a non-finite velocity.
  explicit ConstantVelocityMovement(const Vector3& velocity);
  [[nodiscard]] Vector3 desiredVelocity(const Vector3& position) const override;
  [[nodiscard]] const Vector3& velocity() const { return velocity_; }

 private:
  Vector3 velocity_;
};

/// Rotating movement M_r(p | c, s) = r / |r| s with r perpendicular to p - c (Fig. 6.5c). The
/// text leaves the plane of rotation open; here r = z x (p - c): counter-clockwise seen from
/// above about the vertical axis through c. On that axis (horizontal distance < 1e-9 m) the
/// desired velocity is zero.
class RotatingMovement final : public planning::MovementModel {
 public:
  /// `speed` [m/s] >= 0 (throws std::invalid_argument otherwise or for non-finite input).
  RotatingMovement(const Vector3& center, double speed);
  [[nodiscard]] Vector3 desiredVelocity(const Vector3& position) const override;
  [[nodiscard]] const Vector3& center() const { return center_; }
  [[nodiscard]] double speed() const { return speed_; }

 private:
  Vector3 center_;
  double speed_;
};

/// Repulsive interaction I_r(p, v~, p_r, v_r | f) = v~ + (p - p_r) f / |p - p_r|^3 (Fig. 6.5d):
/// repulsion proportional to f and to the inverse square of the distance. When the obstacle and
/// the robot coincide (distance < 1e-9 m) the direction is undefined and only v~ is returned.
class RepulsiveInteraction final : public planning::InteractionModel {
 public:
  /// `strength` f [m^3/s], finite (throws std::invalid_argument otherwise); f > 0 repels, f < 0
  /// attracts the obstacle to the robot (Table 6.4 exp. 19: f = -0.5).
  explicit RepulsiveInteraction(double strength);
  [[nodiscard]] Vector3 velocity(const Vector3& obstacle_position, const Vector3& desired_velocity,
                                 const Vector3& robot_position,
                                 const Vector3& robot_velocity) const override;
  [[nodiscard]] double strength() const { return strength_; }

 private:
  double strength_;
};

/// The velocity a simulated obstacle executes (Sec. 6.4.1.4): its desired velocity from
/// `movement`, then `interaction` run for every robot and averaged; with no robots (or no
/// interaction model) the desired velocity. `robot_positions` and `robot_velocities` have the
/// same size (throws std::invalid_argument otherwise).
[[nodiscard]] Vector3 interactWithRobots(const planning::MovementModel& movement,
                                         const planning::InteractionModel* interaction,
                                         const Vector3& obstacle_position, const Points& robot_positions,
                                         const Points& robot_velocities);

}  // namespace mrnav::prediction
