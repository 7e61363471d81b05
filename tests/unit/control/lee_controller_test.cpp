#include "control/lee_controller.hpp"
#include "control/reference_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace mrnav::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

ReferenceSample holdAt(const Vector3& p) {
  ReferenceSample r;
  r.position = p;
  return r;
}

double tiltDeg(const Eigen::Quaterniond& q) {
  const Vector3 z = q.toRotationMatrix().col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(LeeController, HoverIsAnEquilibrium) {
  const QuadrotorParams p;
  const LeeController c(p, ControllerConfig{});
  const QuadrotorReferenceModel model(p);
  RigidBodyState s = model.hover(Vector3(1, 2, 3));
  const ControlOutput out = c.compute(s.vehicle(), holdAt(s.position));
  EXPECT_NEAR(out.thrust, p.mass * p.gravity, 1e-12);
  EXPECT_LT(out.torque.norm(), 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.rotor_speeds[i], 453.0, 0.5);
  }
  for (int k = 0; k < 1000; ++k) {
    model.step(s, c.compute(s.vehicle(), holdAt(Vector3(1, 2, 3))).rotor_speeds, 1e-3);
  }
  EXPECT_LT((s.position - Vector3(1, 2, 3)).norm(), 1e-9);
}

TEST(LeeController, DesiredAccelerationIsThePdLawNormalisedByMass) {
  const QuadrotorParams p;
  const ControllerConfig cfg;
  const LeeController c(p, cfg);
  VehicleState s;
  s.position = Vector3(1, -2, 0.5);
  s.velocity = Vector3(0.3, 0, -1);
  ReferenceSample ref;
  ref.acceleration = Vector3(0.1, 0.2, 0.3);
  const Vector3 expected = ref.acceleration - (4.0 * s.position + 2.2 * s.velocity) / p.mass;
  EXPECT_LT((c.desiredAcceleration(s, ref) - expected).norm(), 1e-12);
}

TEST(LeeController, DesiredAttitudeHasTheThrustAxisAndTheYawHeading) {
  const Vector3 b3 = Vector3(0.3, -0.2, 1.0).normalized();
  const Matrix3 r = desiredAttitude(b3, 0.7, Vector3::UnitX());
  EXPECT_LT((r.transpose() * r - Matrix3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.col(2) - b3).norm(), 1e-12);
  // b1_d lies in the plane of b3 and the heading: b2_d is orthogonal to the heading.
  EXPECT_NEAR(r.col(1).dot(Vector3(std::cos(0.7), std::sin(0.7), 0.0)), 0.0, 1e-12);
  // Thrust horizontal along the heading: the fallback axis decides, still a rotation.
  const Matrix3 f = desiredAttitude(Vector3::UnitX(), 0.0, Vector3(0, 0, -1));
  EXPECT_NEAR(f.determinant(), 1.0, 1e-12);
  EXPECT_LT((f.col(2) - Vector3::UnitX()).norm(), 1e-12);
}

TEST(LeeController, NonFiniteStateCommandsZeroSpeeds) {
  const LeeController c(QuadrotorParams{}, ControllerConfig{});
  VehicleState s;
  s.position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.compute(s, holdAt(Vector3::Zero())).rotor_speeds, Vector4::Zero());
}

TEST(LeeController, RejectsInvalidGains) {
  ControllerConfig cfg;
  cfg.attitude_gain.z() = 0.0;
  EXPECT_THROW(LeeController(QuadrotorParams{}, cfg), core::ConfigError);
  cfg = ControllerConfig{};
  cfg.rate_hz = -1.0;
  EXPECT_THROW(LeeController(QuadrotorParams{}, cfg), core::ConfigError);
}

TEST(QuadrotorReferenceModel, FallsFreelyWithStoppedRotorsAndFollowsTheMotorLag) {
  const QuadrotorParams p;
  const QuadrotorReferenceModel model(p);
  RigidBodyState s;
  for (int k = 0; k < 1000; ++k) {
    model.step(s, Vector4::Zero(), 1e-3);
  }
  EXPECT_NEAR(s.position.z(), -0.5 * p.gravity, 1e-9);
  RigidBodyState m = model.hover(Vector3::Zero());
  const double hover = m.rotor_speeds[0];
  const double target = 600.0;
  const int steps = static_cast<int>(std::round(p.motor_time_constant_up / 1e-4));
  for (int k = 0; k < steps; ++k) {
    model.step(m, Vector4::Constant(target), 1e-4);
  }
  EXPECT_NEAR(m.rotor_speeds[0], hover + (1.0 - std::exp(-1.0)) * (target - hover), 1e-3);
}

struct Perturbation {
  std::string name;
  Vector3 position_offset;
  Vector3 velocity;
  Vector3 rotation_axis;
  double rotation_deg;
  Vector3 angular_velocity;
};

class LeeStability : public ::testing::TestWithParam<Perturbation> {};

TEST_P(LeeStability, ReturnsToHoverFromPerturbedStart) {
  const Perturbation& c = GetParam();
  const QuadrotorParams p;
  const LeeController controller(p, ControllerConfig{});
  const QuadrotorReferenceModel model(p);
  const Vector3 goal(0, 0, 5);
  RigidBodyState s = model.hover(goal + c.position_offset);
  s.velocity = c.velocity;
  s.orientation = Eigen::AngleAxisd(c.rotation_deg * kPi / 180.0, c.rotation_axis.normalized());
  s.angular_velocity = c.angular_velocity;
  const ReferenceFunction hold = [&](double) { return holdAt(goal); };
  const TrackingStatistics during = flyClosedLoop(controller, model, s, hold, 6.0);
  // Bounded excursion while recovering, then convergence.
  EXPECT_LT(during.max_error, c.position_offset.norm() + 3.0);
  const TrackingStatistics after = flyClosedLoop(controller, model, s, hold, 4.0);
  EXPECT_LT(after.max_error, 0.01);
  EXPECT_LT(s.velocity.norm(), 0.01);
  EXPECT_LT(tiltDeg(s.orientation), 0.5);
  EXPECT_LT(s.angular_velocity.norm(), 0.01);
}

INSTANTIATE_TEST_SUITE_P(
    Starts, LeeStability,
    ::testing::Values(
        Perturbation{"PositionOffset", Vector3(1, -1, 0.5), Vector3::Zero(), Vector3::UnitX(), 0.0, Vector3::Zero()},
        Perturbation{"Velocity", Vector3::Zero(), Vector3(2, 1, -1), Vector3::UnitX(), 0.0, Vector3::Zero()},
        Perturbation{"Roll45", Vector3::Zero(), Vector3::Zero(), Vector3::UnitX(), 45.0, Vector3::Zero()},
        Perturbation{"Roll90", Vector3::Zero(), Vector3::Zero(), Vector3::UnitX(), 90.0, Vector3::Zero()},
        Perturbation{"Pitch90", Vector3::Zero(), Vector3::Zero(), Vector3::UnitY(), 90.0, Vector3::Zero()},
        Perturbation{"Diagonal90WithOffset", Vector3(0.5, 0.5, 0), Vector3::Zero(), Vector3(1, 1, 0), 90.0,
                     Vector3::Zero()},
        Perturbation{"Yaw90", Vector3::Zero(), Vector3::Zero(), Vector3::UnitZ(), 90.0, Vector3::Zero()},
        Perturbation{"Spinning", Vector3::Zero(), Vector3(1, 0, 0), Vector3::UnitY(), 30.0, Vector3(4, -3, 1)}),
    [](const ::testing::TestParamInfo<Perturbation>& param_info) { return param_info.param.name; });

TEST(LeeController, TracksAFigureEightAtOneMetrePerSecond) {
  const QuadrotorParams p;
  const LeeController controller(p, ControllerConfig{});
  const QuadrotorReferenceModel model(p);
  // Lemniscate of Gerono x = R sin(wt), y = R/2 sin(2wt): peak speed sqrt(2) R w = 1 m/s.
  const double radius = 2.0;
  const double w = 1.0 / (std::sqrt(2.0) * radius);
  const ReferenceFunction eight = [&](double t) {
    ReferenceSample r;
    r.position = Vector3(radius * std::sin(w * t), 0.5 * radius * std::sin(2 * w * t), 2.0);
    r.velocity = Vector3(radius * w * std::cos(w * t), radius * w * std::cos(2 * w * t), 0.0);
    r.acceleration = Vector3(-radius * w * w * std::sin(w * t), -2 * radius * w * w * std::sin(2 * w * t), 0.0);
    return r;
  };
  RigidBodyState s = model.hover(eight(0.0).position);
  s.velocity = eight(0.0).velocity;
  const TrackingStatistics stats = flyClosedLoop(controller, model, s, eight, 2 * kPi / w);
  EXPECT_LT(stats.rms_error, 0.05);
  EXPECT_LT(stats.max_error, 0.1);
  EXPECT_GT(stats.control_steps, 1000);
}

}  // namespace
}  // namespace mrnav::control
