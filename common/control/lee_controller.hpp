#pragma once
/// Geometric tracking controller on SE(3) (Lee, Leok, McClamroch, CDC 2010; dissertation ref.
/// [54]) in the form of the RotorS lee_position_controller: gains are per axis, the position and
/// velocity gains are divided by the mass and the attitude and rate gains by the inertia
/// (Ch. 7.2.3, App. C.6). The desired acceleration is a separate step so that the safety barrier
/// filter (sbc.hpp) can be inserted between it and the attitude loop (Fig. 7.3).

#include "control/allocation.hpp"
#include "control/quadrotor_params.hpp"
#include "core/config.hpp"
#include "core/types.hpp"

#include <Eigen/Geometry>

#include <string>

namespace mrnav::control {

/// Gains and rate of the Lee controller. Defaults: RotorS's values for the AscTec Hummingbird.
struct ControllerConfig {
  /// K_x: position error gain per world axis [N/m], > 0; the acceleration gain is K_x / m.
  Vector3 position_gain{4.0, 4.0, 4.0};
  /// K_v: velocity error gain per world axis [N s/m], > 0; the acceleration gain is K_v / m.
  Vector3 velocity_gain{2.2, 2.2, 2.2};
  /// K_R: attitude error gain per body axis [N m/rad], > 0; angular acceleration gain K_R / J.
  Vector3 attitude_gain{0.7, 0.7, 0.035};
  /// K_w: angular rate error gain per body axis [N m s/rad], > 0; angular acceleration gain K_w / J.
  Vector3 angular_rate_gain{0.1, 0.1, 0.025};
  /// Control rate [Hz], > 0: how often the loop samples the reference and commands the motors
  /// (App. C.6: 50-100 Hz).
  double rate_hz{100.0};

  template <class V>
  void visitFields(V& v) {
    v("position_gain", position_gain, "K_x per world axis [N/m], > 0");
    v("velocity_gain", velocity_gain, "K_v per world axis [N s/m], > 0");
    v("attitude_gain", attitude_gain, "K_R per body axis [N m/rad], > 0");
    v("angular_rate_gain", angular_rate_gain, "K_w per body axis [N m s/rad], > 0");
    v("rate_hz", rate_hz, "control rate [Hz], > 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// One sample of the reference trajectory: the controller's desired state.
struct ReferenceSample {
  Vector3 position{Vector3::Zero()};      ///< [m], world
  Vector3 velocity{Vector3::Zero()};      ///< [m/s], world
  Vector3 acceleration{Vector3::Zero()};  ///< feed-forward [m/s^2], world
  double yaw{0.0};                        ///< [rad] (App. C.6 sets it to 0)
  double yaw_rate{0.0};                   ///< [rad/s]
};

/// Rigid-body state the controller feeds back on.
struct VehicleState {
  Vector3 position{Vector3::Zero()};                               ///< [m], world
  Vector3 velocity{Vector3::Zero()};                               ///< [m/s], world
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< body -> world, unit
  Vector3 angular_velocity{Vector3::Zero()};                       ///< [rad/s], body
};

/// What the controller computed in one step.
struct ControlOutput {
  Vector3 acceleration{Vector3::Zero()};  ///< commanded acceleration, gravity excluded [m/s^2], world
  Matrix3 desired_attitude{Matrix3::Identity()};  ///< R_d (columns b1_d, b2_d, b3_d), body -> world
  Vector3 attitude_error{Vector3::Zero()};        ///< e_R = 0.5 vee(R_d'R - R'R_d) [-]
  double thrust{0.0};                             ///< collective thrust along body z [N]
  Vector3 torque{Vector3::Zero()};                ///< body torque [N m]
  Vector4 rotor_speeds{Vector4::Zero()};          ///< commanded speeds [rad/s], in [0, w_max]
};

/// The Lee controller of one vehicle. Value type; stateless between steps.
class LeeController {
 public:
  /// Throws core::ConfigError for an invalid config, std::invalid_argument for invalid params.
  LeeController(const QuadrotorParams& params, const ControllerConfig& config);

  /// Position loop: a_d = a_ref - (K_x (p - p_ref) + K_v (v - v_ref)) / m [m/s^2], world frame,
  /// gravity excluded (the "desired body acceleration" SBC filters, Fig. 7.3).
  [[nodiscard]] Vector3 desiredAcceleration(const VehicleState& state, const ReferenceSample& ref) const;

  /// Attitude loop and allocation for a commanded acceleration `acceleration` (gravity excluded):
  /// F = m (a + g e3), b3_d = F / |F|, b1_d from `yaw`, T = F . R e3,
  /// tau = J (-(K_R / J) e_R - (K_w / J) e_w) + w x J w with e_w = w - R'R_d (0, 0, yaw_rate),
  /// rotor speeds by RotorAllocation::rotorSpeeds. Non-finite inputs give zero rotor speeds.
  [[nodiscard]] ControlOutput command(const VehicleState& state, const Vector3& acceleration, double yaw,
                                      double yaw_rate = 0.0) const;

  /// command(state, desiredAcceleration(state, ref), ref.yaw, ref.yaw_rate).
  [[nodiscard]] ControlOutput compute(const VehicleState& state, const ReferenceSample& ref) const;

  [[nodiscard]] const RotorAllocation& allocation() const { return allocation_; }
  [[nodiscard]] const ControllerConfig& config() const { return config_; }
  [[nodiscard]] const QuadrotorParams& params() const { return allocation_.params(); }

 private:
  RotorAllocation allocation_;
  ControllerConfig config_;
};

/// The desired attitude R_d whose third column is `thrust_direction` (unit) and whose first column
/// lies in the plane spanned by `thrust_direction` and (cos yaw, sin yaw, 0). When those two are
/// parallel (thrust horizontal along the yaw heading), the first column is taken from
/// `fallback_x` (the current body x axis) instead.
[[nodiscard]] Matrix3 desiredAttitude(const Vector3& thrust_direction, double yaw, const Vector3& fallback_x);

/// e_R = 0.5 vee(R_d'R - R'R_d), the attitude error of Lee et al. (|e_R| = sin of the angle).
[[nodiscard]] Vector3 attitudeError(const Matrix3& desired, const Matrix3& actual);

}  // namespace mrnav::control
