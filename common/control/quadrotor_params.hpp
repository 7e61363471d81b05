#pragma once
/// Physical parameters of a "+"-layout quadrotor, shared by the rigid-body dynamics (sim/) and
/// the controller (common/control). Defaults are the AscTec Hummingbird of RotorS
/// (docs/control.md; the seed guide's vehicle model, Ch. 7.2 and App. C.6).

#include <string>

#include "core/config.hpp"
#include "core/types.hpp"

namespace mrnav::control {

/// Vehicle and motor parameters of one quadrotor. Rotor i sits on the body axis at angle
/// i * 90 deg from +x (front, left, back, right), spinning cw, ccw, cw, ccw (seen from above).
struct QuadrotorParams {
  double mass{0.716};                                     ///< [kg], > 0
  Vector3 inertia_diagonal{0.007, 0.007, 0.012};          ///< body inertia diag [kg m^2], > 0
  double arm_length{0.17};                                ///< rotor distance from the centre [m], > 0
  double thrust_coefficient{8.54858e-6};                  ///< k_f: thrust = k_f w^2 [N s^2/rad^2], > 0
  double moment_coefficient{0.016};                       ///< k_m: reaction torque = k_m thrust [m], > 0
  double motor_time_constant_up{0.0125};                  ///< first-order lag, speeding up [s], > 0
  double motor_time_constant_down{0.025};                 ///< first-order lag, slowing down [s], > 0
  double max_rotor_speed{838.0};                          ///< [rad/s], > 0
  double rotor_drag_coefficient{8.06428e-5};              ///< c_d: drag = -|w| c_d v_perp [N s/m per rad/s], >= 0
  double rolling_moment_coefficient{1e-6};                ///< rolling moment per |w| and m/s [N m s^2/rad], >= 0
  double gravity{9.81};                                   ///< [m/s^2], > 0

  template <class V>
  void visitFields(V& v) {
    v("mass", mass, "vehicle mass [kg], > 0");
    v("inertia_diagonal", inertia_diagonal, "body inertia diagonal [kg m^2], each > 0");
    v("arm_length", arm_length, "rotor distance from the centre [m], > 0");
    v("thrust_coefficient", thrust_coefficient, "k_f, thrust = k_f w^2 [N s^2/rad^2], > 0");
    v("moment_coefficient", moment_coefficient, "k_m, reaction torque = k_m thrust [m], > 0");
    v("motor_time_constant_up", motor_time_constant_up, "motor lag when speeding up [s], > 0");
    v("motor_time_constant_down", motor_time_constant_down, "motor lag when slowing down [s], > 0");
    v("max_rotor_speed", max_rotor_speed, "rotor speed limit [rad/s], > 0");
    v("rotor_drag_coefficient", rotor_drag_coefficient, "rotor drag c_d [N s/m per rad/s], >= 0");
    v("rolling_moment_coefficient", rolling_moment_coefficient,
      "rolling moment coefficient [N m s^2/rad], >= 0");
    v("gravity", gravity, "gravitational acceleration [m/s^2], > 0");
  }
  void validate(core::Violations& out, const std::string& path) const {
    out.require(mass > 0, core::joinPath(path, "mass"), "> 0", mass);
    for (int i = 0; i < 3; ++i) {
      out.require(inertia_diagonal[i] > 0, core::joinPath(path, "inertia_diagonal"), "> 0 per axis",
                  inertia_diagonal[i]);
    }
    out.require(arm_length > 0, core::joinPath(path, "arm_length"), "> 0", arm_length);
    out.require(thrust_coefficient > 0, core::joinPath(path, "thrust_coefficient"), "> 0",
                thrust_coefficient);
    out.require(moment_coefficient > 0, core::joinPath(path, "moment_coefficient"), "> 0",
                moment_coefficient);
    out.require(motor_time_constant_up > 0, core::joinPath(path, "motor_time_constant_up"), "> 0",
                motor_time_constant_up);
    out.require(motor_time_constant_down > 0, core::joinPath(path, "motor_time_constant_down"),
                "> 0", motor_time_constant_down);
    out.require(max_rotor_speed > 0, core::joinPath(path, "max_rotor_speed"), "> 0", max_rotor_speed);
    out.require(rotor_drag_coefficient >= 0, core::joinPath(path, "rotor_drag_coefficient"), ">= 0",
                rotor_drag_coefficient);
    out.require(rolling_moment_coefficient >= 0, core::joinPath(path, "rolling_moment_coefficient"),
                ">= 0", rolling_moment_coefficient);
    out.require(gravity > 0, core::joinPath(path, "gravity"), "> 0", gravity);
  }
};

}  // namespace mrnav::control
