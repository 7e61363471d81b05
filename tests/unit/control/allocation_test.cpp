#include "control/allocation.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace mrnav::control {
namespace {

TEST(RotorAllocation, RoundTripsWrenchAndSquaredSpeeds) {
  const RotorAllocation alloc{QuadrotorParams{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(0.0, 838.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector4 w(speed(rng), speed(rng), speed(rng), speed(rng));
    const Vector4 wrench = alloc.wrenchOfSpeeds(w);
    const Vector4 back = alloc.rotorSpeeds(wrench);
    EXPECT_LT((back - w).norm(), 1e-6 * 838.0) << "trial " << trial;
    EXPECT_LT((alloc.wrench(alloc.speedsSquared(wrench)) - wrench).norm(), 1e-9 * (1.0 + wrench.norm()));
  }
  EXPECT_LT((alloc.matrix() * alloc.inverse() - Matrix4::Identity()).norm(), 1e-9);
}

TEST(RotorAllocation, HoverSpeedOfTheHummingbirdIs453) {
  const QuadrotorParams p;
  const RotorAllocation alloc{p};
  EXPECT_NEAR(alloc.hoverSpeed(), 453.0, 0.5);
  const Vector4 w = alloc.rotorSpeeds(Vector4(p.mass * p.gravity, 0.0, 0.0, 0.0));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(w[i], alloc.hoverSpeed(), 1e-9);
  }
}

TEST(RotorAllocation, TorqueSignsFollowThePlusLayout) {
  const RotorAllocation alloc{QuadrotorParams{}};
  const double hover = alloc.hoverSpeed();
  // Faster left rotor (1): positive roll torque; faster back rotor (2): positive pitch torque;
  // faster clockwise rotors (0, 2): positive yaw torque.
  EXPECT_GT(alloc.wrenchOfSpeeds(Vector4(hover, hover + 10, hover, hover))[1], 0.0);
  EXPECT_GT(alloc.wrenchOfSpeeds(Vector4(hover, hover, hover + 10, hover))[2], 0.0);
  EXPECT_GT(alloc.wrenchOfSpeeds(Vector4(hover + 10, hover, hover + 10, hover))[3], 0.0);
  EXPECT_NEAR(alloc.wrenchOfSpeeds(Vector4(hover + 10, hover, hover + 10, hover))[1], 0.0, 1e-12);
}

TEST(RotorAllocation, ClampsToZeroAndMaximumSpeed) {
  const QuadrotorParams p;
  const RotorAllocation alloc{p};
  const Vector4 huge = alloc.rotorSpeeds(Vector4(1e3, 0.0, 0.0, 0.0));
  const Vector4 negative = alloc.rotorSpeeds(Vector4(-5.0, 0.0, 0.0, 0.0));
  const Vector4 torque_only = alloc.rotorSpeeds(Vector4(0.0, 0.5, 0.0, 0.0));
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(huge[i], p.max_rotor_speed);
    EXPECT_DOUBLE_EQ(negative[i], 0.0);
    EXPECT_GE(torque_only[i], 0.0);
    EXPECT_LE(torque_only[i], p.max_rotor_speed);
  }
  EXPECT_GT(torque_only[1], 0.0);
  EXPECT_DOUBLE_EQ(torque_only[3], 0.0);
}

TEST(RotorAllocation, RejectsInvalidParameters) {
  QuadrotorParams p;
  p.mass = -1.0;
  EXPECT_THROW(RotorAllocation{p}, std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::control
