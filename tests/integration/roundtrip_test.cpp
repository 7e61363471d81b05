// Publish/subscribe round trip of every message family between two participants, over shared
// memory + UDP (mrnav_link_clean) and over UDP only (mrnav_link_clean_udp).
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace mrnav::dds {
namespace {

using namespace testing;

class RoundTrip : public ::testing::TestWithParam<const char*> {
 protected:
  /// Participants live for the whole suite: a process that creates more participants than the
  /// profiles' maxInitialPeersRange (32) is not found through the unicast initial peers
  /// (multicast may be unavailable on lo), and ctest runs each test in its own process anyway.
  static void SetUpTestSuite() {
    loadProfiles();
    // Two participants of one process must use their transports, not intra-process delivery.
    disableIntraprocessDelivery();
    for (const char* p : {qos::kLinkClean, qos::kLinkCleanUdp}) {
      pairs().emplace(
          p, std::make_pair(
                 std::make_unique<Participant>(p, options(std::string("rt_sender_") + p)),
                 std::make_unique<Participant>(p, options(std::string("rt_receiver_") + p))));
    }
  }
  static void TearDownTestSuite() { pairs().clear(); }

  using Pair = std::pair<std::unique_ptr<Participant>, std::unique_ptr<Participant>>;
  static std::map<std::string, Pair>& pairs() {
    static std::map<std::string, Pair> p;
    return p;
  }

  void SetUp() override {
    sender_ = pairs().at(GetParam()).first.get();
    receiver_ = pairs().at(GetParam()).second.get();
    context_.robots = RobotRegistry::firstN(4);
  }

  /// Sends `sample` (again every 250 ms, for best-effort classes) until the receiver decodes one.
  template <class Msg>
  typename MessageTraits<Msg>::Sample roundTrip(const std::string& name,
                                                const typename MessageTraits<Msg>::Sample& sample,
                                                const char* writer_profile,
                                                const char* reader_profile) {
    const std::string topic = uniqueTopic(std::string(GetParam()) + "/" + name);
    Reader<Msg> reader(*receiver_, topic, reader_profile, context_);
    Writer<Msg> writer(*sender_, topic, writer_profile);
    EXPECT_TRUE(writer.waitForMatched(1, 20s));
    EXPECT_TRUE(reader.waitForMatched(1, 20s));
    std::vector<typename MessageTraits<Msg>::Sample> got;
    auto next_write = std::chrono::steady_clock::now();
    const bool arrived = eventually([&] {
      if (std::chrono::steady_clock::now() >= next_write) {
        writer.write(sample);
        next_write += 250ms;
      }
      reader.waitForData(20ms);
      for (auto& s : reader.take()) {
        got.push_back(std::move(s));
      }
      return !got.empty();
    });
    EXPECT_TRUE(arrived) << name;
    EXPECT_EQ(reader.statistics().rejections.total(), 0u)
        << reader.statistics().rejections.last_detail;
    return got.empty() ? sample : got.front();
  }

  SampleHeader header(std::uint32_t robot, const char* frame = frames::kWorld) const {
    SampleHeader h;
    h.stamp_s = 100.5;
    h.robot_id = RobotId{robot};
    h.frame_id = frame;
    return h;
  }

  Participant* sender_{nullptr};
  Participant* receiver_{nullptr};
  ValidationContext context_;
};

TEST_P(RoundTrip, StateFamilies) {
  ClockSample tick;
  tick.header.stamp_s = 42.0;
  tick.wall_time_s = 1.7e9;
  tick.real_time_factor = 0.9;
  EXPECT_DOUBLE_EQ(
      roundTrip<msgs::Clock>("clock", tick, qos::kStateWriter, qos::kStateReader).header.stamp_s,
      42.0);

  OdometrySample odo;
  odo.header = header(1);
  odo.position = Vector3(1, 2, 3);
  odo.velocity = Vector3(0.1, 0.2, 0.3);
  const auto odo_out =
      roundTrip<msgs::Odometry>("odometry", odo, qos::kStateWriter, qos::kStateReader);
  EXPECT_EQ(odo_out.position, odo.position);
  EXPECT_EQ(odo_out.header.robot_id, RobotId{1});

  TeammateShapeStateSample mate;
  mate.header = header(2);
  mate.shape = geometry::AlignedBox(Vector3(-0.2, -0.2, -0.1), Vector3(0.2, 0.2, 0.1));
  mate.position = Vector3(4, 5, 1);
  EXPECT_EQ(
      roundTrip<msgs::TeammateShapeState>("teammates", mate, qos::kStateWriter, qos::kStateReader)
          .shape,
      mate.shape);

  DynamicObstaclesSample dyn;
  dyn.header = header(kNoRobot.value);
  for (std::uint32_t i = 0; i < 50; ++i) {
    dyn.obstacles.push_back(
        {i, geometry::AlignedBox(Vector3(-0.5, -0.5, -0.5), Vector3(0.5, 0.5, 0.5)),
         Vector3(i, 0, 1), Vector3(0, 1, 0)});
  }
  EXPECT_EQ(roundTrip<msgs::DynamicObstacleShapesStates>("dynamic", dyn, qos::kStateWriter,
                                                         qos::kStateReader)
                .obstacles.size(),
            50u);

  BehaviorPredictionsSample pred;
  pred.header = header(3);
  BehaviorModel m;
  m.movement = MovementModelKind::kRotating;
  m.rotation_center = Vector3(1, 1, 0);
  m.desired_speed = 0.5;
  m.probability = 0.7;
  pred.predictions.push_back({9, {m}});
  const auto pred_out = roundTrip<msgs::BehaviorPredictions>("predictions", pred, qos::kStateWriter,
                                                             qos::kStateReader);
  ASSERT_EQ(pred_out.predictions.size(), 1u);
  EXPECT_EQ(pred_out.predictions[0].models[0].movement, MovementModelKind::kRotating);

  SeparatingHyperplanesSample planes;
  planes.header = header(0);
  planes.hyperplanes.push_back({RobotId{1}, geometry::Hyperplane(Vector3(0, 0, 1), -2.0)});
  EXPECT_DOUBLE_EQ(roundTrip<msgs::SeparatingHyperplanes>("hyperplanes", planes, qos::kStateWriter,
                                                          qos::kStateReader)
                       .hyperplanes.at(0)
                       .plane.offset(),
                   -2.0);
}

TEST_P(RoundTrip, CommandFamily) {
  MotorSpeedsSample cmd;
  cmd.header = header(1, frames::kBody);
  cmd.speeds_radps = {500, 510, 520, 530};
  EXPECT_EQ(roundTrip<msgs::MotorSpeeds>("motors", cmd, qos::kCommandWriter, qos::kCommandReader)
                .speeds_radps,
            cmd.speeds_radps);
}

TEST_P(RoundTrip, SignalFamilies) {
  PlanningSignalSample sig;
  sig.header = header(2, frames::kNone);
  sig.planning_start_s = 99.25;
  sig.iteration = 17;
  const auto sig_out =
      roundTrip<msgs::PlanningSignal>("signals", sig, qos::kSignalWriter, qos::kSignalReader);
  EXPECT_DOUBLE_EQ(sig_out.planning_start_s, 99.25);
  EXPECT_EQ(sig_out.iteration, 17u);

  CollisionEventSample col;
  col.header = header(1);
  col.kind = CollisionKind::kDynamicObstacle;
  col.other_id = 12;
  col.penetration_depth = 0.01;
  EXPECT_EQ(
      roundTrip<msgs::CollisionEvent>("collisions", col, qos::kSignalWriter, qos::kSignalReader)
          .kind,
      CollisionKind::kDynamicObstacle);

  GoalReachedEventSample goal;
  goal.header = header(0);
  goal.goal = Vector3(7, 8, 1);
  goal.goal_index = 3;
  EXPECT_EQ(roundTrip<msgs::GoalReachedEvent>("goals", goal, qos::kSignalWriter, qos::kSignalReader)
                .goal_index,
            3u);

  LifecycleEventSample life;
  life.header.stamp_s = 1.7e9;
  life.process_name = "world";
  life.state = LifecycleState::kConfigured;
  life.detail = "seed 7";
  EXPECT_EQ(
      roundTrip<msgs::LifecycleEvent>("lifecycle", life, qos::kSignalWriter, qos::kSignalReader)
          .detail,
      "seed 7");
}

TEST_P(RoundTrip, TrajectoryFamily) {
  TrajectorySample traj;
  traj.header = header(3);
  traj.activation_time_s = 101.0;
  traj.plan_id = 5;
  Points cps{Vector3(0, 0, 1), Vector3(1, 0, 1), Vector3(2, 0, 1),
             Vector3(3, 1, 1), Vector3(4, 1, 1), Vector3(5, 1, 1)};
  traj.trajectory = splines::PiecewiseBezier(
      {splines::Bezier(cps, 0.5), splines::Bezier(cps, 0.25), splines::Bezier(cps, 1.0)});
  const auto out = roundTrip<msgs::Trajectory>("trajectory", traj, qos::kTrajectoryWriter,
                                               qos::kTrajectoryReader);
  ASSERT_EQ(out.trajectory.size(), 3u);
  EXPECT_DOUBLE_EQ(out.trajectory.duration(), 1.75);
  EXPECT_EQ(out.trajectory.piece(2).controlPoints()[4], Vector3(4, 1, 1));
  EXPECT_DOUBLE_EQ(out.activation_time_s, 101.0);
}

TEST_P(RoundTrip, LargeFragmentedMap) {
  StaticObstaclesSample map;
  map.header = header(kNoRobot.value);
  map.map_version = 2;
  for (int i = 0; i < 20000; ++i) {
    const Vector3 lo(i % 100, (i / 100) % 100, i / 10000);
    map.obstacles.push_back(
        {geometry::AlignedBox(lo, lo + Vector3::Constant(0.5)), 0.5 + 0.5 * (i % 2)});
  }
  const auto out = roundTrip<msgs::StaticObstacles>("map", map, qos::kMapWriter, qos::kMapReader);
  ASSERT_EQ(out.obstacles.size(), 20000u);
  EXPECT_EQ(out.obstacles[12345].box, map.obstacles[12345].box);
  EXPECT_DOUBLE_EQ(out.obstacles[12345].existence_probability, 1.0);
}

TEST_P(RoundTrip, LateJoinerGetsTheCurrentTrajectory) {
  const std::string topic = uniqueTopic(std::string(GetParam()) + "/late_joiner");
  Writer<msgs::Trajectory> writer(*sender_, topic, qos::kTrajectoryWriter);
  TrajectorySample traj;
  traj.header = header(1);
  traj.activation_time_s = 3.0;
  traj.trajectory =
      splines::PiecewiseBezier({splines::Bezier(Points{Vector3(0, 0, 0), Vector3(1, 1, 1)}, 2.0)});
  for (std::uint64_t id = 1; id <= 3; ++id) {
    traj.plan_id = id;
    ASSERT_TRUE(writer.write(traj));
  }
  Reader<msgs::Trajectory> reader(*receiver_, topic, qos::kTrajectoryReader, context_);
  std::vector<TrajectorySample> got;
  ASSERT_TRUE(eventually([&] {
    reader.waitForData(20ms);
    for (auto& s : reader.take()) {
      got.push_back(std::move(s));
    }
    return !got.empty();
  }));
  EXPECT_EQ(got.back().plan_id, 3u) << "TRANSIENT_LOCAL, KEEP_LAST 1 per robot";
}

INSTANTIATE_TEST_SUITE_P(Links, RoundTrip, ::testing::Values(qos::kLinkClean, qos::kLinkCleanUdp),
                         [](const auto& param_info) { return std::string(param_info.param); });

}  // namespace
}  // namespace mrnav::dds
