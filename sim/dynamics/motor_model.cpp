#include "dynamics/motor_model.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>

namespace mrnav::sim {

double motorStep(double speed, double command, double dt, const control::QuadrotorParams& params) {
  const double target = std::clamp(command, 0.0, params.max_rotor_speed);
  const double tau = target > speed ? params.motor_time_constant_up : params.motor_time_constant_down;
  return target + (speed - target) * std::exp(-dt / tau);
}

MotorSet::MotorSet(const control::QuadrotorParams& params, const RotorSpeeds& initial) : params_(params) {
  for (std::size_t i = 0; i < speeds_.size(); ++i) {
    speeds_[i] = std::clamp(initial[i], 0.0, params_.max_rotor_speed);
  }
}

void MotorSet::step(const RotorSpeeds& command, double dt) {
  for (std::size_t i = 0; i < speeds_.size(); ++i) {
    speeds_[i] = motorStep(speeds_[i], command[i], dt, params_);
  }
}

Vector3 rotorPosition(const control::QuadrotorParams& params, int i) {
  // Exact axis directions (front, left, back, right), no trigonometric round-off.
  static constexpr double kCos[4] = {1.0, 0.0, -1.0, 0.0};
  static constexpr double kSin[4] = {0.0, 1.0, 0.0, -1.0};
  return Vector3(params.arm_length * kCos[i], params.arm_length * kSin[i], 0.0);
}

BodyWrench rotorWrench(const control::QuadrotorParams& params, const RotorSpeeds& speeds,
                       const Vector3& body_velocity) {
  const Vector3 v_perp(body_velocity.x(), body_velocity.y(), 0.0);
  BodyWrench w;
  for (int i = 0; i < 4; ++i) {
    const double omega = speeds[static_cast<std::size_t>(i)];
    const double thrust = params.thrust_coefficient * omega * omega;
    const Vector3 r = rotorPosition(params, i);
    const Vector3 thrust_force(0.0, 0.0, thrust);
    const Vector3 drag = -std::abs(omega) * params.rotor_drag_coefficient * v_perp;
    const double spin = i % 2 == 0 ? 1.0 : -1.0;  // cw rotors (0, 2) react ccw (+z)
    w.force += thrust_force + drag;
    w.torque += r.cross(thrust_force + drag);
    w.torque += Vector3(0.0, 0.0, spin * params.moment_coefficient * thrust);
    w.torque += -std::abs(omega) * params.rolling_moment_coefficient * v_perp;
  }
  return w;
}

double hoverSpeed(const control::QuadrotorParams& params) {
  return std::sqrt(params.mass * params.gravity / (4.0 * params.thrust_coefficient));
}

}  // namespace mrnav::sim
