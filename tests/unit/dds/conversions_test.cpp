#include "dds/conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrnav::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ValidationContext threeRobots() {
  ValidationContext c;
  c.robots = RobotRegistry::firstN(3);
  return c;
}

SampleHeader header(std::uint32_t robot, const char* frame = frames::kWorld) {
  SampleHeader h;
  h.stamp_s = 12.25;
  h.time_source = TimeSource::kSim;
  h.robot_id = RobotId{robot};
  h.frame_id = frame;
  h.seq = 7;
  return h;
}

splines::PiecewiseBezier twoPieces() {
  Points a{Vector3(0, 0, 1), Vector3(1, 0, 1), Vector3(2, 1, 1), Vector3(3, 1, 1)};
  Points b{Vector3(3, 1, 1), Vector3(4, 1, 1), Vector3(5, 2, 2)};
  return splines::PiecewiseBezier({splines::Bezier(a, 0.5), splines::Bezier(b, 1.25)});
}

TrajectorySample trajectory() {
  TrajectorySample s;
  s.header = header(1);
  s.activation_time_s = 13.5;
  s.plan_id = 42;
  s.trajectory = twoPieces();
  return s;
}

TEST(Time, RoundTripsAndCarriesNanoseconds) {
  EXPECT_DOUBLE_EQ(toSeconds(toTime(12.25)), 12.25);
  const msgs::Time t = toTime(1.9999999999);
  EXPECT_EQ(t.sec(), 2);
  EXPECT_EQ(t.nanosec(), 0u);
  const msgs::Time w = toTime(1700000000.123456);
  EXPECT_EQ(w.sec(), 1700000000);
  EXPECT_NEAR(static_cast<double>(w.nanosec()), 123456000.0, 1000.0);
}

TEST(Conversions, TrajectoryRoundTrip) {
  const TrajectorySample in = trajectory();
  const msgs::Trajectory m = toMessage(in);
  EXPECT_EQ(m.robot_id(), 1u);
  ASSERT_EQ(m.pieces().size(), 2u);
  EXPECT_EQ(m.pieces()[0].degree(), 3);
  EXPECT_EQ(m.pieces()[1].control_points().size(), 3u);
  const auto out = fromMessage(m, threeRobots());
  ASSERT_TRUE(out.ok()) << out.detail;
  EXPECT_DOUBLE_EQ(out.value->activation_time_s, 13.5);
  EXPECT_EQ(out.value->plan_id, 42u);
  EXPECT_EQ(out.value->header.seq, 7u);
  ASSERT_EQ(out.value->trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(out.value->trajectory.duration(), 1.75);
  EXPECT_EQ(out.value->trajectory.piece(1).controlPoints()[2], Vector3(5, 2, 2));
}

TEST(Conversions, RejectsControlPointCountThatDisagreesWithDegree) {
  msgs::Trajectory m = toMessage(trajectory());
  m.pieces()[0].degree(5);
  const auto out = fromMessage(m, threeRobots());
  EXPECT_FALSE(out.ok());
  EXPECT_EQ(out.reason, RejectReason::kBadSize);
}

TEST(Conversions, RejectsAbsurdOrNonPositiveDurations) {
  msgs::Trajectory zero = toMessage(trajectory());
  zero.pieces()[1].duration(0.0);
  EXPECT_EQ(fromMessage(zero, threeRobots()).reason, RejectReason::kBadDuration);
  msgs::Trajectory huge = toMessage(trajectory());
  huge.pieces()[1].duration(1e9);
  EXPECT_EQ(fromMessage(huge, threeRobots()).reason, RejectReason::kBadDuration);
  msgs::Trajectory nan = toMessage(trajectory());
  nan.pieces()[1].duration(kNaN);
  EXPECT_EQ(fromMessage(nan, threeRobots()).reason, RejectReason::kNonFinite);
}

TEST(Conversions, RejectsNonFiniteControlPointsAndEmptyTrajectories) {
  msgs::Trajectory m = toMessage(trajectory());
  m.pieces()[0].control_points()[2].y(kInf);
  EXPECT_EQ(fromMessage(m, threeRobots()).reason, RejectReason::kNonFinite);
  msgs::Trajectory empty = toMessage(trajectory());
  empty.pieces().clear();
  EXPECT_EQ(fromMessage(empty, threeRobots()).reason, RejectReason::kBadSize);
}

TEST(Conversions, RejectsUnknownRobotsAndKeyMismatch) {
  msgs::Trajectory unknown = toMessage(trajectory());
  unknown.robot_id(9);
  unknown.header().robot_id(9);
  EXPECT_EQ(fromMessage(unknown, threeRobots()).reason, RejectReason::kUnknownRobot);
  msgs::Trajectory global = toMessage(trajectory());
  global.robot_id(msgs::NO_ROBOT);
  global.header().robot_id(msgs::NO_ROBOT);
  EXPECT_EQ(fromMessage(global, ValidationContext{}).reason, RejectReason::kUnknownRobot);
  msgs::Trajectory mismatch = toMessage(trajectory());
  mismatch.robot_id(2);
  EXPECT_EQ(fromMessage(mismatch, threeRobots()).reason, RejectReason::kKeyMismatch);
}

TEST(Conversions, EmptyRegistryAcceptsAnyRobot) {
  msgs::Trajectory m = toMessage(trajectory());
  m.robot_id(1000);
  m.header().robot_id(1000);
  EXPECT_TRUE(fromMessage(m, ValidationContext{}).ok());
}

TEST(Conversions, RejectsWrongFrameAndBadTimes) {
  msgs::Trajectory body = toMessage(trajectory());
  body.header().frame_id("body");
  EXPECT_EQ(fromMessage(body, threeRobots()).reason, RejectReason::kBadFrame);
  msgs::Trajectory nanos = toMessage(trajectory());
  nanos.header().stamp().nanosec(1000000000u);
  EXPECT_EQ(fromMessage(nanos, threeRobots()).reason, RejectReason::kBadTime);
  msgs::Trajectory negative = toMessage(trajectory());
  negative.activation_time().sec(-5);
  EXPECT_EQ(fromMessage(negative, threeRobots()).reason, RejectReason::kBadTime);
}

TEST(Conversions, OdometryRoundTripAndQuaternionCheck) {
  OdometrySample in;
  in.header = header(2);
  in.position = Vector3(1, 2, 3);
  in.velocity = Vector3(0.5, 0, -0.5);
  in.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3::UnitZ()));
  in.angular_velocity = Vector3(0, 0, 0.1);
  const msgs::Odometry m = toMessage(in);
  const auto out = fromMessage(m, threeRobots());
  ASSERT_TRUE(out.ok()) << out.detail;
  EXPECT_EQ(out.value->position, in.position);
  EXPECT_NEAR(out.value->orientation.angularDistance(in.orientation), 0.0, 1e-12);
  msgs::Odometry bad = m;
  bad.orientation().w(3.0);
  EXPECT_FALSE(fromMessage(bad, threeRobots()).ok());
  msgs::Odometry scaled = m;
  scaled.orientation().w(0.5);
  EXPECT_EQ(fromMessage(scaled, threeRobots()).reason, RejectReason::kInvalidGeometry);
  msgs::Odometry fast = m;
  fast.velocity().x(1e7);
  EXPECT_EQ(fromMessage(fast, threeRobots()).reason, RejectReason::kOutOfRange);
}

TEST(Conversions, MotorSpeedsRejectNegativeAndNaN) {
  MotorSpeedsSample in;
  in.header = header(0, frames::kBody);
  in.speeds_radps = {400, 410, 420, 430};
  const msgs::MotorSpeeds m = toMessage(in);
  ASSERT_TRUE(fromMessage(m, threeRobots()).ok());
  msgs::MotorSpeeds negative = m;
  negative.speeds()[1] = -1.0;
  EXPECT_EQ(fromMessage(negative, threeRobots()).reason, RejectReason::kOutOfRange);
  msgs::MotorSpeeds nan = m;
  nan.speeds()[3] = kNaN;
  EXPECT_EQ(fromMessage(nan, threeRobots()).reason, RejectReason::kNonFinite);
  msgs::MotorSpeeds world_frame = m;
  world_frame.header().frame_id("world");
  EXPECT_EQ(fromMessage(world_frame, threeRobots()).reason, RejectReason::kBadFrame);
}

TEST(Conversions, StaticObstaclesWithProbabilities) {
  StaticObstaclesSample in;
  in.header = header(kNoRobot.value);
  in.map_version = 3;
  in.obstacles.push_back({geometry::AlignedBox(Vector3(0, 0, 0), Vector3(1, 1, 1)), 1.0});
  in.obstacles.push_back({geometry::AlignedBox(Vector3(2, 0, 0), Vector3(3, 1, 2)), 0.4});
  const msgs::StaticObstacles m = toMessage(in);
  const auto out = fromMessage(m, threeRobots());
  ASSERT_TRUE(out.ok()) << out.detail;
  ASSERT_EQ(out.value->obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(out.value->obstacles[1].existence_probability, 0.4);
  EXPECT_EQ(out.value->obstacles[1].box, in.obstacles[1].box);
  msgs::StaticObstacles inverted = m;
  inverted.obstacles()[0].box().min_corner().x(5.0);
  EXPECT_EQ(fromMessage(inverted, threeRobots()).reason, RejectReason::kInvalidGeometry);
  msgs::StaticObstacles probability = m;
  probability.obstacles()[1].existence_probability(1.5);
  EXPECT_EQ(fromMessage(probability, threeRobots()).reason, RejectReason::kOutOfRange);
}

TEST(Conversions, HyperplanesAreUnitAndAgainstOtherKnownRobots) {
  SeparatingHyperplanesSample in;
  in.header = header(0);
  in.hyperplanes.push_back({RobotId{1}, geometry::Hyperplane(Vector3(1, 0, 0), -0.5)});
  in.hyperplanes.push_back({RobotId{2}, geometry::Hyperplane(Vector3(0, 2, 0), 1.0)});
  const msgs::SeparatingHyperplanes m = toMessage(in);
  const auto out = fromMessage(m, threeRobots());
  ASSERT_TRUE(out.ok()) << out.detail;
  EXPECT_EQ(out.value->hyperplanes[1].other, RobotId{2});
  EXPECT_NEAR(out.value->hyperplanes[1].plane.normal().norm(), 1.0, 1e-12);
  msgs::SeparatingHyperplanes zero = m;
  zero.hyperplanes()[0].normal().x(0.0);
  EXPECT_EQ(fromMessage(zero, threeRobots()).reason, RejectReason::kInvalidGeometry);
  msgs::SeparatingHyperplanes self = m;
  self.hyperplanes()[0].other_robot_id(0);
  EXPECT_EQ(fromMessage(self, threeRobots()).reason, RejectReason::kUnknownRobot);
  msgs::SeparatingHyperplanes twice = m;
  twice.hyperplanes()[1].other_robot_id(1);
  EXPECT_EQ(fromMessage(twice, threeRobots()).reason, RejectReason::kBadSize);
}

TEST(Conversions, PredictionsProbabilitiesSumToAtMostOne) {
  BehaviorPredictionsSample in;
  in.header = header(1);
  ObstaclePrediction p;
  p.obstacle_id = 5;
  BehaviorModel goal;
  goal.movement = MovementModelKind::kGoalAttractive;
  goal.goal = Vector3(3, 3, 1);
  goal.desired_speed = 1.0;
  goal.interaction = InteractionModelKind::kRepulsive;
  goal.repulsion_strength = 0.5;
  goal.probability = 0.6;
  BehaviorModel constant;
  constant.velocity = Vector3(1, 0, 0);
  constant.probability = 0.4;
  p.models = {goal, constant};
  in.predictions.push_back(p);
  const msgs::BehaviorPredictions m = toMessage(in);
  const auto out = fromMessage(m, threeRobots());
  ASSERT_TRUE(out.ok()) << out.detail;
  EXPECT_EQ(out.value->predictions[0].models[0].movement, MovementModelKind::kGoalAttractive);
  EXPECT_EQ(out.value->predictions[0].models[0].interaction, InteractionModelKind::kRepulsive);
  msgs::BehaviorPredictions over = m;
  over.predictions()[0].models()[1].probability(0.5);
  EXPECT_EQ(fromMessage(over, threeRobots()).reason, RejectReason::kOutOfRange);
  msgs::BehaviorPredictions enum_value = m;
  enum_value.predictions()[0].models()[0].movement(static_cast<msgs::MovementModelKind>(17));
  EXPECT_EQ(fromMessage(enum_value, threeRobots()).reason, RejectReason::kOutOfRange);
}

TEST(Conversions, DynamicObstacleIdsAreUnique) {
  DynamicObstaclesSample in;
  in.header = header(kNoRobot.value);
  in.obstacles.push_back({4,
                          geometry::AlignedBox(Vector3(-0.5, -0.5, -0.5), Vector3(0.5, 0.5, 0.5)),
                          Vector3(1, 1, 1), Vector3(0, 1, 0)});
  in.obstacles.push_back(in.obstacles.front());
  in.obstacles.back().obstacle_id = 8;
  const msgs::DynamicObstacleShapesStates m = toMessage(in);
  ASSERT_TRUE(fromMessage(m, threeRobots()).ok());
  msgs::DynamicObstacleShapesStates dup = m;
  dup.obstacles()[1].obstacle_id(4);
  EXPECT_EQ(fromMessage(dup, threeRobots()).reason, RejectReason::kBadSize);
}

TEST(Conversions, SignalsClockAndEventsRoundTrip) {
  PlanningSignalSample sig;
  sig.header = header(2, frames::kNone);
  sig.planning_start_s = 10.5;
  sig.iteration = 11;
  const auto s = fromMessage(toMessage(sig), threeRobots());
  ASSERT_TRUE(s.ok()) << s.detail;
  EXPECT_DOUBLE_EQ(s.value->planning_start_s, 10.5);

  ClockSample tick;
  tick.header.stamp_s = 3.0;
  tick.wall_time_s = 1.7e9;
  tick.real_time_factor = 0.8;
  ASSERT_TRUE(fromMessage(toMessage(tick), threeRobots()).ok());
  ClockSample wall_tick = tick;
  wall_tick.header.time_source = TimeSource::kWall;
  EXPECT_EQ(fromMessage(toMessage(wall_tick), threeRobots()).reason, RejectReason::kBadTime);

  CollisionEventSample col;
  col.header = header(1);
  col.kind = CollisionKind::kTeammate;
  col.other_id = 2;
  col.ended = true;
  const auto c = fromMessage(toMessage(col), threeRobots());
  ASSERT_TRUE(c.ok()) << c.detail;
  EXPECT_EQ(c.value->kind, CollisionKind::kTeammate);
  EXPECT_TRUE(c.value->ended);

  LifecycleEventSample life;
  life.header.stamp_s = 1.7e9;
  life.process_name = "commander";
  life.state = LifecycleState::kRunning;
  const auto l = fromMessage(toMessage(life), threeRobots());
  ASSERT_TRUE(l.ok()) << l.detail;
  EXPECT_EQ(l.value->state, LifecycleState::kRunning);
  LifecycleEventSample anonymous = life;
  anonymous.process_name.clear();
  EXPECT_EQ(fromMessage(toMessage(anonymous), threeRobots()).reason, RejectReason::kBadSize);

  GoalReachedEventSample goal;
  goal.header = header(0);
  goal.goal = Vector3(1, 2, 3);
  ASSERT_TRUE(fromMessage(toMessage(goal), threeRobots()).ok());

  TeammateShapeStateSample mate;
  mate.header = header(2);
  mate.shape = geometry::AlignedBox(Vector3(-0.1, -0.1, -0.1), Vector3(0.1, 0.1, 0.1));
  const auto t = fromMessage(toMessage(mate), threeRobots());
  ASSERT_TRUE(t.ok()) << t.detail;
  EXPECT_EQ(t.value->shape, mate.shape);
}

TEST(RejectionCounters, CountByReason) {
  RejectionCounters c;
  c.add(RejectReason::kNonFinite, "a");
  c.add(RejectReason::kNonFinite, "b");
  c.add(RejectReason::kBadSize, "c");
  EXPECT_EQ(c.count(RejectReason::kNonFinite), 2u);
  EXPECT_EQ(c.total(), 3u);
  EXPECT_EQ(c.last_detail, "c");
  EXPECT_STREQ(toString(RejectReason::kUnknownRobot), "unknown_robot");
}

}  // namespace
}  // namespace mrnav::dds
