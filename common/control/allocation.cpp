#include "control/allocation.hpp"

#include "core/config.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

namespace mrnav::control {
namespace {

QuadrotorParams validated(const QuadrotorParams& params) {
  core::Violations v;
  params.validate(v, "vehicle");
  if (!v.empty()) {
    std::string text = "invalid quadrotor parameters:";
    for (const std::string& item : v.items()) {
      text += " " + item + ";";
    }
    throw std::invalid_argument(text);
  }
  return params;
}

}  // namespace

RotorAllocation::RotorAllocation(const QuadrotorParams& params) : params_(validated(params)) {
  const double kf = params_.thrust_coefficient;
  const double l = params_.arm_length;
  const double km = params_.moment_coefficient;
  // Columns: rotors front (+x), left (+y), back (-x), right (-y); thrust f_i = k_f w_i^2 at r_i
  // gives tau = r_i x (0, 0, f_i); spin directions cw, ccw, cw, ccw give +-k_m f_i about z.
  matrix_ << kf, kf, kf, kf,          //
      0.0, l * kf, 0.0, -l * kf,      //
      -l * kf, 0.0, l * kf, 0.0,      //
      km * kf, -km * kf, km * kf, -km * kf;
  inverse_ = matrix_.inverse();
}

Vector4 RotorAllocation::rotorSpeeds(const Vector4& thrust_torque) const {
  const double max_sq = params_.max_rotor_speed * params_.max_rotor_speed;
  return speedsSquared(thrust_torque).cwiseMax(0.0).cwiseMin(max_sq).cwiseSqrt();
}

double RotorAllocation::hoverSpeed() const {
  return std::sqrt(params_.mass * params_.gravity / (4.0 * params_.thrust_coefficient));
}

}  // namespace mrnav::control
