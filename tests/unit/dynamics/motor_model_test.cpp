#include "dynamics/motor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mrnav::sim {
namespace {

control::QuadrotorParams hummingbird() { return control::QuadrotorParams{}; }

TEST(MotorModel, StepResponseMatchesTheFirstOrderClosedForm) {
  const control::QuadrotorParams p = hummingbird();
  // Speeding up 0 -> 600 rad/s with tau_up; then slowing to 200 rad/s with tau_down.
  double w = 0.0;
  const double dt = 0.001;
  for (int k = 1; k <= 100; ++k) {
    w = motorStep(w, 600.0, dt, p);
    const double t = k * dt;
    EXPECT_NEAR(w, 600.0 * (1.0 - std::exp(-t / p.motor_time_constant_up)), 1e-9) << "t = " << t;
  }
  const double w0 = w;
  for (int k = 1; k <= 100; ++k) {
    w = motorStep(w, 200.0, dt, p);
    const double t = k * dt;
    EXPECT_NEAR(w, 200.0 + (w0 - 200.0) * std::exp(-t / p.motor_time_constant_down), 1e-9) << "t = " << t;
  }
}

TEST(MotorModel, OneLongStepEqualsManyShortOnes) {
  const control::QuadrotorParams p = hummingbird();
  double fine = 100.0;
  for (int k = 0; k < 1000; ++k) {
    fine = motorStep(fine, 500.0, 1e-5, p);
  }
  EXPECT_NEAR(fine, motorStep(100.0, 500.0, 0.01, p), 1e-9);
}

TEST(MotorModel, CommandsAreClampedToTheSpeedLimit) {
  const control::QuadrotorParams p = hummingbird();
  double w = 0.0;
  for (int k = 0; k < 10000; ++k) {
    w = motorStep(w, 5000.0, 0.001, p);
  }
  EXPECT_NEAR(w, p.max_rotor_speed, 1e-9);
  EXPECT_LE(w, p.max_rotor_speed);
  EXPECT_GE(motorStep(10.0, -50.0, 1.0, p), 0.0);
}

TEST(MotorModel, HummingbirdHoverSpeedIs453RadPerSecond) {
  const control::QuadrotorParams p = hummingbird();
  const double hover = hoverSpeed(p);
  EXPECT_NEAR(hover, 453.0, 0.5);
  const BodyWrench w = rotorWrench(p, RotorSpeeds{hover, hover, hover, hover}, Vector3::Zero());
  EXPECT_NEAR(w.force.z(), p.mass * p.gravity, 1e-9);
  EXPECT_NEAR(w.torque.norm(), 0.0, 1e-12);
}

TEST(MotorModel, WrenchOfEachRotor) {
  const control::QuadrotorParams p = hummingbird();
  const double w = 400.0;
  const double f = p.thrust_coefficient * w * w;
  // Front rotor alone: thrust up, nose-up (negative) pitch torque, ccw (+z) reaction torque.
  const BodyWrench front = rotorWrench(p, RotorSpeeds{w, 0, 0, 0}, Vector3::Zero());
  EXPECT_NEAR(front.force.z(), f, 1e-12);
  EXPECT_NEAR(front.torque.y(), -p.arm_length * f, 1e-12);
  EXPECT_NEAR(front.torque.z(), p.moment_coefficient * f, 1e-12);
  // Left rotor alone: positive roll torque, cw (-z) reaction torque.
  const BodyWrench left = rotorWrench(p, RotorSpeeds{0, w, 0, 0}, Vector3::Zero());
  EXPECT_NEAR(left.torque.x(), p.arm_length * f, 1e-12);
  EXPECT_NEAR(left.torque.z(), -p.moment_coefficient * f, 1e-12);
}

TEST(MotorModel, RotorDragAndRollingMomentOpposeLateralVelocity) {
  const control::QuadrotorParams p = hummingbird();
  const double w = 450.0;
  const Vector3 v(2.0, -1.0, 3.0);  // the axial part (z) produces no drag
  const BodyWrench with = rotorWrench(p, RotorSpeeds{w, w, w, w}, v);
  const BodyWrench without = rotorWrench(p, RotorSpeeds{w, w, w, w}, Vector3::Zero());
  const Vector3 v_perp(2.0, -1.0, 0.0);
  EXPECT_TRUE((with.force - without.force).isApprox(-4.0 * w * p.rotor_drag_coefficient * v_perp, 1e-12));
  EXPECT_TRUE((with.torque - without.torque).isApprox(-4.0 * w * p.rolling_moment_coefficient * v_perp, 1e-9));
}

}  // namespace
}  // namespace mrnav::sim
