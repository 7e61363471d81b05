#include "control/lee_controller.hpp"

#include <cmath>

namespace mrnav::control {
namespace {

Vector3 vee(const Matrix3& m) { return Vector3(m(2, 1), m(0, 2), m(1, 0)); }

bool finite(const VehicleState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.orientation.coeffs().allFinite() &&
         s.angular_velocity.allFinite() && s.orientation.norm() > 0.5;
}

void requirePositive(core::Violations& out, const std::string& path, const char* key, const Vector3& v) {
  out.require(v.allFinite() && v.minCoeff() > 0.0, core::joinPath(path, key), "> 0 per axis", v.transpose());
}

}  // namespace

void ControllerConfig::validate(core::Violations& out, const std::string& path) const {
  requirePositive(out, path, "position_gain", position_gain);
  requirePositive(out, path, "velocity_gain", velocity_gain);
  requirePositive(out, path, "attitude_gain", attitude_gain);
  requirePositive(out, path, "angular_rate_gain", angular_rate_gain);
  out.require(std::isfinite(rate_hz) && rate_hz > 0.0, core::joinPath(path, "rate_hz"), "> 0", rate_hz);
}

LeeController::LeeController(const QuadrotorParams& params, const ControllerConfig& config)
    : allocation_(params), config_(config) {
  core::validateConfig(config_, "controller");
}

Matrix3 desiredAttitude(const Vector3& thrust_direction, double yaw, const Vector3& fallback_x) {
  const Vector3& b3 = thrust_direction;
  const Vector3 heading(std::cos(yaw), std::sin(yaw), 0.0);
  Vector3 b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) {
    b2 = b3.cross(fallback_x);
    if (b2.norm() < 1e-6) {
      b2 = b3.unitOrthogonal();
    }
  }
  b2.normalize();
  Matrix3 r;
  r.col(0) = b2.cross(b3);
  r.col(1) = b2;
  r.col(2) = b3;
  return r;
}

Vector3 attitudeError(const Matrix3& desired, const Matrix3& actual) {
  return 0.5 * vee(desired.transpose() * actual - actual.transpose() * desired);
}

Vector3 LeeController::desiredAcceleration(const VehicleState& state, const ReferenceSample& ref) const {
  const double m = params().mass;
  const Vector3 position_error = state.position - ref.position;
  const Vector3 velocity_error = state.velocity - ref.velocity;
  return ref.acceleration - (config_.position_gain.cwiseProduct(position_error) +
                             config_.velocity_gain.cwiseProduct(velocity_error)) /
                                m;
}

ControlOutput LeeController::command(const VehicleState& state, const Vector3& acceleration, double yaw,
                                     double yaw_rate) const {
  ControlOutput out;
  out.acceleration = acceleration;
  if (!finite(state) || !acceleration.allFinite() || !std::isfinite(yaw) || !std::isfinite(yaw_rate)) {
    return out;
  }
  const QuadrotorParams& p = params();
  const Matrix3 r = state.orientation.normalized().toRotationMatrix();
  const Vector3 force = p.mass * (acceleration + p.gravity * Vector3::UnitZ());
  // A free-fall command (F = 0) has no direction; keep the body axis, i.e. hold the attitude.
  const Vector3 b3 = force.norm() > 1e-9 ? Vector3(force.normalized()) : Vector3(r.col(2));
  out.desired_attitude = desiredAttitude(b3, yaw, r.col(0));
  out.attitude_error = attitudeError(out.desired_attitude, r);
  const Vector3 desired_rate = r.transpose() * out.desired_attitude * Vector3(0.0, 0.0, yaw_rate);
  const Vector3 rate_error = state.angular_velocity - desired_rate;
  const Vector3& j = p.inertia_diagonal;
  const Vector3 angular_acceleration = -config_.attitude_gain.cwiseQuotient(j).cwiseProduct(out.attitude_error) -
                                       config_.angular_rate_gain.cwiseQuotient(j).cwiseProduct(rate_error);
  const Vector3 jw = j.cwiseProduct(state.angular_velocity);
  out.torque = j.cwiseProduct(angular_acceleration) + state.angular_velocity.cross(jw);
  out.thrust = force.dot(r.col(2));
  Vector4 wrench;
  wrench << out.thrust, out.torque;
  out.rotor_speeds = allocation_.rotorSpeeds(wrench);
  return out;
}

ControlOutput LeeController::compute(const VehicleState& state, const ReferenceSample& ref) const {
  return command(state, desiredAcceleration(state, ref), ref.yaw, ref.yaw_rate);
}

}  // namespace mrnav::control
