#pragma once
/// Reference rigid-body model of a quadrotor for tests and benchmarks of the controller: Newton-
/// Euler equations of the vehicle of QuadrotorParams (thrust k_f w^2 per rotor, reaction torque
/// k_m k_f w^2, rotor drag -|w| c_d v_perp, rolling moment -|w| c_rm v_perp, gravity), a first-
/// order motor lag with separate up/down time constants, integrated by classical RK4 with the
/// command held over the step. It models no ground, no contacts and no wind; it is the yardstick
/// the controller is tuned and tested against, not the world's dynamics (sim/).

#include "control/allocation.hpp"
#include "control/lee_controller.hpp"
#include "control/quadrotor_params.hpp"
#include "core/types.hpp"

#include <Eigen/Geometry>

#include <functional>

namespace mrnav::control {

/// Full state of the reference model.
struct RigidBodyState {
  Vector3 position{Vector3::Zero()};                               ///< [m], world
  Vector3 velocity{Vector3::Zero()};                               ///< [m/s], world
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< body -> world, unit
  Vector3 angular_velocity{Vector3::Zero()};                       ///< [rad/s], body
  Vector4 rotor_speeds{Vector4::Zero()};                           ///< actual rotor speeds [rad/s], >= 0

  /// The part the controller feeds back on.
  [[nodiscard]] VehicleState vehicle() const { return {position, velocity, orientation, angular_velocity}; }
};

/// The reference model. Value type.
class QuadrotorReferenceModel {
 public:
  /// Throws std::invalid_argument when params are invalid.
  explicit QuadrotorReferenceModel(const QuadrotorParams& params);

  /// Advances `state` by dt > 0 [s] with rotor speed command `command` [rad/s] (clamped to
  /// [0, w_max]) held constant; one RK4 step, orientation renormalised afterwards.
  void step(RigidBodyState& state, const Vector4& command, double dt) const;

  /// Hovering at `position`: level, at rest, every rotor at the hover speed.
  [[nodiscard]] RigidBodyState hover(const Vector3& position) const;

  [[nodiscard]] const QuadrotorParams& params() const { return allocation_.params(); }

 private:
  struct Derivative {
    Vector3 velocity;
    Vector3 acceleration;
    Eigen::Vector4d orientation_rate;  // quaternion coefficients (x, y, z, w)
    Vector3 angular_acceleration;
    Vector4 rotor_acceleration;
  };
  [[nodiscard]] Derivative derivative(const RigidBodyState& s, const Vector4& command) const;

  RotorAllocation allocation_;
};

/// Position tracking error statistics of a closed-loop flight.
struct TrackingStatistics {
  double rms_error{0.0};  ///< root mean square of |p - p_ref| over control steps [m]
  double max_error{0.0};  ///< largest |p - p_ref| [m]
  int control_steps{0};
};

/// The reference sample at time t [s].
using ReferenceFunction = std::function<ReferenceSample(double)>;

/// Flies `state` from t = 0 to `duration` [s] under `controller`: the controller runs at its
/// rate_hz on the state at each control instant, the model integrates with steps of at most
/// `physics_dt` [s] in between. Errors are sampled at control instants t >= `skip` [s].
[[nodiscard]] TrackingStatistics flyClosedLoop(const LeeController& controller, const QuadrotorReferenceModel& model,
                                               RigidBodyState& state, const ReferenceFunction& reference,
                                               double duration, double physics_dt = 1e-3, double skip = 0.0);

}  // namespace mrnav::control
