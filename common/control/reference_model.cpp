#include "control/reference_model.hpp"

#include <algorithm>
#include <cmath>

namespace mrnav::control {

QuadrotorReferenceModel::QuadrotorReferenceModel(const QuadrotorParams& params) : allocation_(params) {}

RigidBodyState QuadrotorReferenceModel::hover(const Vector3& position) const {
  RigidBodyState s;
  s.position = position;
  s.rotor_speeds = Vector4::Constant(allocation_.hoverSpeed());
  return s;
}

QuadrotorReferenceModel::Derivative QuadrotorReferenceModel::derivative(const RigidBodyState& s,
                                                                        const Vector4& command) const {
  const QuadrotorParams& p = params();
  const Eigen::Quaterniond q = s.orientation.normalized();
  const Matrix3 r = q.toRotationMatrix();
  const Vector4 w = s.rotor_speeds.cwiseMax(0.0);
  const Vector4 wrench = allocation_.wrenchOfSpeeds(w);
  // Air-relative velocity in the body frame, perpendicular to the rotor axes (body z).
  Vector3 v_body = r.transpose() * s.velocity;
  v_body.z() = 0.0;
  const double sum_speed = w.sum();
  const Vector3 drag_body = -sum_speed * p.rotor_drag_coefficient * v_body;
  const Vector3 rolling_moment = -sum_speed * p.rolling_moment_coefficient * v_body;

  Derivative d;
  d.velocity = s.velocity;
  d.acceleration = r * (Vector3(0.0, 0.0, wrench[0]) + drag_body) / p.mass - p.gravity * Vector3::UnitZ();
  const Vector3& j = p.inertia_diagonal;
  const Vector3& omega = s.angular_velocity;
  const Vector3 torque = wrench.tail<3>() + rolling_moment;
  d.angular_acceleration = (torque - omega.cross(j.cwiseProduct(omega))).cwiseQuotient(j);
  const Eigen::Quaterniond rate = q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  d.orientation_rate = 0.5 * rate.coeffs();
  for (int i = 0; i < 4; ++i) {
    const double tau = command[i] > w[i] ? p.motor_time_constant_up : p.motor_time_constant_down;
    d.rotor_acceleration[i] = (command[i] - w[i]) / tau;
  }
  return d;
}

void QuadrotorReferenceModel::step(RigidBodyState& state, const Vector4& command, double dt) const {
  const Vector4 cmd = command.cwiseMax(0.0).cwiseMin(params().max_rotor_speed);
  const auto advance = [&](const RigidBodyState& s, const Derivative& d, double h) {
    RigidBodyState out;
    out.position = s.position + h * d.velocity;
    out.velocity = s.velocity + h * d.acceleration;
    out.orientation.coeffs() = s.orientation.coeffs() + h * d.orientation_rate;
    out.angular_velocity = s.angular_velocity + h * d.angular_acceleration;
    out.rotor_speeds = s.rotor_speeds + h * d.rotor_acceleration;
    return out;
  };
  const Derivative k1 = derivative(state, cmd);
  const Derivative k2 = derivative(advance(state, k1, 0.5 * dt), cmd);
  const Derivative k3 = derivative(advance(state, k2, 0.5 * dt), cmd);
  const Derivative k4 = derivative(advance(state, k3, dt), cmd);
  const double w = dt / 6.0;
  state.position += w * (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity);
  state.velocity += w * (k1.acceleration + 2.0 * k2.acceleration + 2.0 * k3.acceleration + k4.acceleration);
  state.orientation.coeffs() +=
      w * (k1.orientation_rate + 2.0 * k2.orientation_rate + 2.0 * k3.orientation_rate + k4.orientation_rate);
  state.orientation.normalize();
  state.angular_velocity += w * (k1.angular_acceleration + 2.0 * k2.angular_acceleration +
                                 2.0 * k3.angular_acceleration + k4.angular_acceleration);
  state.rotor_speeds += w * (k1.rotor_acceleration + 2.0 * k2.rotor_acceleration + 2.0 * k3.rotor_acceleration +
                             k4.rotor_acceleration);
  state.rotor_speeds = state.rotor_speeds.cwiseMax(0.0);
}

TrackingStatistics flyClosedLoop(const LeeController& controller, const QuadrotorReferenceModel& model,
                                 RigidBodyState& state, const ReferenceFunction& reference, double duration,
                                 double physics_dt, double skip) {
  TrackingStatistics stats;
  const double control_dt = 1.0 / controller.config().rate_hz;
  const int substeps = std::max(1, static_cast<int>(std::ceil(control_dt / physics_dt - 1e-9)));
  const double h = control_dt / substeps;
  const auto steps = static_cast<long>(std::floor(duration / control_dt + 1e-9));
  double sum_sq = 0.0;
  for (long k = 0; k < steps; ++k) {
    const double t = double(k) * control_dt;
    const ReferenceSample ref = reference(t);
    if (t >= skip - 1e-12) {
      const double e = (state.position - ref.position).norm();
      sum_sq += e * e;
      stats.max_error = std::max(stats.max_error, e);
      ++stats.control_steps;
    }
    const ControlOutput out = controller.compute(state.vehicle(), ref);
    for (int i = 0; i < substeps; ++i) {
      model.step(state, out.rotor_speeds, h);
    }
  }
  stats.rms_error = stats.control_steps > 0 ? std::sqrt(sum_sq / stats.control_steps) : 0.0;
  return stats;
}

}  // namespace mrnav::control
