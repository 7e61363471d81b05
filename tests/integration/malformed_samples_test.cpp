// Malformed inbound samples are rejected and counted per reason by the receiving reader; valid
// samples around them still arrive.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "dds/conversions.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace mrnav::dds {
namespace {

using namespace testing;

class MalformedSamples : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    loadProfiles();
    disableIntraprocessDelivery();
    sender() = std::make_unique<Participant>(qos::kLinkCleanUdp, options("malformed_sender"));
    receiver() = std::make_unique<Participant>(qos::kLinkCleanUdp, options("malformed_receiver"));
  }
  static void TearDownTestSuite() {
    sender().reset();
    receiver().reset();
  }
  static std::unique_ptr<Participant>& sender() {
    static std::unique_ptr<Participant> p;
    return p;
  }
  static std::unique_ptr<Participant>& receiver() {
    static std::unique_ptr<Participant> p;
    return p;
  }
  void SetUp() override { context_.robots = RobotRegistry::firstN(4); }

  ValidationContext context_;
};

msgs::Trajectory validTrajectory(std::uint32_t robot) {
  TrajectorySample s;
  s.header.stamp_s = 5.0;
  s.header.robot_id = RobotId{robot};
  s.activation_time_s = 5.5;
  s.trajectory = splines::PiecewiseBezier(
      {splines::Bezier(Points{Vector3(0, 0, 1), Vector3(1, 0, 1), Vector3(2, 0, 1)}, 1.0)});
  return toMessage(s);
}

TEST_F(MalformedSamples, TrajectoriesAreRejectedAndCountedByReason) {
  const std::string topic = uniqueTopic("malformed_trajectories");
  // Signal class: reliable, KEEP_LAST 32 per robot, so every test sample is delivered.
  Reader<msgs::Trajectory> reader(*receiver(), topic, qos::kSignalReader, context_);
  Writer<msgs::Trajectory> writer(*sender(), topic, qos::kSignalWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 20s));
  ASSERT_TRUE(reader.waitForMatched(1, 20s));

  msgs::Trajectory nan = validTrajectory(0);
  nan.pieces()[0].control_points()[1].x(std::numeric_limits<double>::quiet_NaN());
  msgs::Trajectory wrong_count = validTrajectory(0);
  wrong_count.pieces()[0].degree(7);
  msgs::Trajectory unknown = validTrajectory(9);
  msgs::Trajectory mismatch = validTrajectory(1);
  mismatch.header().robot_id(2);
  msgs::Trajectory absurd = validTrajectory(2);
  absurd.pieces()[0].duration(1e12);

  std::vector<TrajectorySample> accepted;
  ASSERT_TRUE(sendAndAccount(writer, reader,
                             std::vector<msgs::Trajectory>{validTrajectory(0), nan, wrong_count, unknown,
                                                           mismatch, absurd, validTrajectory(3)},
                             accepted));
  const ReaderStatistics st = reader.statistics();
  EXPECT_EQ(st.accepted, 2u);
  ASSERT_EQ(accepted.size(), 2u);
  EXPECT_EQ(accepted[0].header.robot_id, RobotId{0});
  EXPECT_EQ(accepted[1].header.robot_id, RobotId{3});
  EXPECT_EQ(st.rejections.count(RejectReason::kNonFinite), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kBadSize), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kUnknownRobot), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kKeyMismatch), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kBadDuration), 1u);
  EXPECT_EQ(st.rejections.total(), 5u);
}

TEST_F(MalformedSamples, MapsAndStatesAreValidatedToo) {
  const std::string topic = uniqueTopic("malformed_maps");
  Reader<msgs::StaticObstacles> reader(*receiver(), topic, qos::kSignalReader, context_);
  Writer<msgs::StaticObstacles> writer(*sender(), topic, qos::kSignalWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 20s));
  ASSERT_TRUE(reader.waitForMatched(1, 20s));
  StaticObstaclesSample map;
  map.header.robot_id = kNoRobot;
  map.obstacles.push_back({geometry::AlignedBox(Vector3(0, 0, 0), Vector3(1, 1, 1)), 0.9});
  msgs::StaticObstacles good = toMessage(map);
  msgs::StaticObstacles inverted = good;
  inverted.obstacles()[0].box().max_corner().z(-3.0);
  msgs::StaticObstacles probability = good;
  probability.obstacles()[0].existence_probability(-0.1);
  msgs::StaticObstacles frame = good;
  frame.header().frame_id("body");
  std::vector<StaticObstaclesSample> accepted;
  ASSERT_TRUE(sendAndAccount(writer, reader, std::vector<msgs::StaticObstacles>{good, inverted, probability, frame},
                             accepted));
  const ReaderStatistics st = reader.statistics();
  EXPECT_EQ(st.accepted, 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kInvalidGeometry), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kOutOfRange), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kBadFrame), 1u);
}

}  // namespace
}  // namespace mrnav::dds
