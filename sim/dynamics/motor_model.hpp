#pragma once
/// The motor-speed plugin of one quadrotor (the RotorS motor model; Ch. 7.2 and App. C.6 of the
/// seed guide): per motor a first-order lag towards the commanded speed with separate time
/// constants for speeding up and slowing down, and a speed limit; per rotor thrust k_f w^2 along
/// the body z axis at the rotor's arm position, reaction torque +-k_m * thrust about body z
/// (cw rotors 0 and 2 push the body ccw), rotor drag -|w| c_d v_perp and rolling moment
/// -|w| c_rm v_perp, where v_perp is the body-frame velocity of the centre of mass
/// perpendicular to the rotor axis. docs/physics.md.

#include <array>

#include "control/quadrotor_params.hpp"
#include "core/types.hpp"

namespace mrnav::sim {

using RotorSpeeds = std::array<double, 4>;

/// First-order lag of one motor, integrated exactly for a command held over the step:
/// w(t + dt) = c + (w(t) - c) exp(-dt / tau), tau = tau_up when c > w(t), tau_down otherwise,
/// with c the command clamped to [0, max_rotor_speed].
[[nodiscard]] double motorStep(double speed, double command, double dt, const control::QuadrotorParams& params);

/// The four motors of one vehicle. Regular value type.
class MotorSet {
 public:
  /// Motors at `initial` speeds [rad/s] (clamped to the limit).
  MotorSet(const control::QuadrotorParams& params, const RotorSpeeds& initial);
  /// Advances every motor by dt [s] > 0 towards `command`.
  void step(const RotorSpeeds& command, double dt);
  [[nodiscard]] const RotorSpeeds& speeds() const { return speeds_; }

 private:
  control::QuadrotorParams params_;
  RotorSpeeds speeds_{};
};

/// Force and torque on the body, body frame.
struct BodyWrench {
  Vector3 force{Vector3::Zero()};   ///< [N]
  Vector3 torque{Vector3::Zero()};  ///< [N m], about the centre of mass
};

/// Rotor position i in the body frame: arm_length along the axis at i * 90 deg from +x.
[[nodiscard]] Vector3 rotorPosition(const control::QuadrotorParams& params, int i);
/// The wrench of the four rotors spinning at `speeds` [rad/s] with the centre of mass moving at
/// `body_velocity` [m/s, body frame] (gravity not included).
[[nodiscard]] BodyWrench rotorWrench(const control::QuadrotorParams& params, const RotorSpeeds& speeds,
                                     const Vector3& body_velocity);
/// The rotor speed at which four equal rotors carry the weight: sqrt(m g / (4 k_f)) [rad/s].
[[nodiscard]] double hoverSpeed(const control::QuadrotorParams& params);

}  // namespace mrnav::sim
