// A behaviour prediction of common/prediction survives the trip to the BehaviorPredictions IDL
// and back over real Fast DDS (UDP), and malformed prediction samples are rejected and counted
// by the receiving reader.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "dds/behavior_conversions.hpp"
#include "dds/conversions.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"
#include "prediction/behavior_models.hpp"
#include "prediction/behavior_predictor.hpp"

namespace mrnav::dds {
namespace {

using namespace testing;

// The suite's sender and receiver (UDP only), alive for the whole suite.
struct Participants {
  std::unique_ptr<Participant> sender;
  std::unique_ptr<Participant> receiver;
};
std::unique_ptr<Participants>& participants() {
  static std::unique_ptr<Participants> p;
  return p;
}

class PredictionConversion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    loadProfiles();
    disableIntraprocessDelivery();
    participants() = std::make_unique<Participants>(
        Participants{std::make_unique<Participant>(qos::kLinkCleanUdp, options("prediction_sender")),
                     std::make_unique<Participant>(qos::kLinkCleanUdp, options("prediction_receiver"))});
  }
  static void TearDownTestSuite() { participants().reset(); }
  void SetUp() override { context_.robots = RobotRegistry::firstN(4); }
  Participant& sender() { return *participants()->sender; }
  Participant& receiver() { return *participants()->receiver; }

  ValidationContext context_;
};

// A prediction fitted by BehaviorPredictor from a rotating obstacle repelled by the robot.
prediction::Prediction fittedPrediction() {
  prediction::BehaviorPredictor predictor;
  const prediction::RotatingMovement movement(Vector3(0.3, -0.2, 1.0), 1.0);
  const prediction::RepulsiveInteraction interaction(0.4);
  Vector3 p(3.3, -0.2, 2.0);
  Vector3 robot(4.5, -1.5, 2.0);
  for (int k = 0; k < 20; ++k) {
    prediction::Observation o;
    o.t = 0.1 * k;
    o.obstacle_position = p;
    o.obstacle_velocity = interaction.velocity(p, movement.desiredVelocity(p), robot, Vector3::Zero());
    o.robot_position = robot;
    o.robot_velocity = Vector3(0, 1.5, 0);
    EXPECT_TRUE(predictor.observe(4, o));
    p += o.obstacle_velocity * 0.1;
    robot += o.robot_velocity * 0.1;
  }
  return predictor.predict(4);
}

BehaviorPredictionsSample sampleOf(const prediction::Prediction& prediction) {
  BehaviorPredictionsSample s;
  s.header.stamp_s = 12.5;
  s.header.robot_id = RobotId{2};
  s.header.frame_id = frames::kWorld;
  s.predictions.push_back(toSample(4, prediction));
  return s;
}

TEST_F(PredictionConversion, FittedPredictionRoundTripsFaithfully) {
  const prediction::Prediction fitted = fittedPrediction();
  ASSERT_EQ(fitted.behaviors.size(), 3u);
  const std::string topic = uniqueTopic("prediction_roundtrip");
  Reader<msgs::BehaviorPredictions> reader(receiver(), topic, qos::kEventReader, context_);
  Writer<msgs::BehaviorPredictions> writer(sender(), topic, qos::kEventWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 20s));
  ASSERT_TRUE(reader.waitForMatched(1, 20s));
  ASSERT_TRUE(writer.write(sampleOf(fitted)));
  std::vector<BehaviorPredictionsSample> got;
  ASSERT_TRUE(eventually([&] {
    reader.waitForData(20ms);
    for (auto& s : reader.take()) {
      got.push_back(std::move(s));
    }
    return !got.empty();
  }));
  ASSERT_EQ(got.front().predictions.size(), 1u);
  EXPECT_EQ(got.front().predictions[0].obstacle_id, 4u);
  EXPECT_EQ(got.front().header.robot_id, RobotId{2});
  const std::vector<planning::BehaviorHypothesis> back = toHypotheses(got.front().predictions[0]);
  ASSERT_EQ(back.size(), fitted.behaviors.size());
  // Same kinds, parameters, probabilities and hence the same vector fields (bit-exact: doubles
  // travel unchanged through CDR).
  const Points probes{Vector3(0, 0, 0), Vector3(3, -1, 2), Vector3(-4, 5, 1)};
  for (std::size_t j = 0; j < back.size(); ++j) {
    EXPECT_EQ(back[j].probability, fitted.behaviors[j].probability);
    EXPECT_EQ(typeid(*back[j].movement), typeid(*fitted.behaviors[j].movement));
    ASSERT_NE(back[j].interaction, nullptr);
    for (const Vector3& q : probes) {
      EXPECT_EQ(back[j].movement->desiredVelocity(q), fitted.behaviors[j].movement->desiredVelocity(q));
      const Vector3 desired = fitted.behaviors[j].movement->desiredVelocity(q);
      EXPECT_EQ(back[j].interaction->velocity(q, desired, Vector3(1, 1, 1), Vector3::Zero()),
                fitted.behaviors[j].interaction->velocity(q, desired, Vector3(1, 1, 1), Vector3::Zero()));
    }
  }
  EXPECT_EQ(reader.statistics().rejections.total(), 0u);
}

TEST_F(PredictionConversion, MalformedPredictionsAreRejectedAndCounted) {
  const std::string topic = uniqueTopic("prediction_malformed");
  Reader<msgs::BehaviorPredictions> reader(receiver(), topic, qos::kEventReader, context_);
  Writer<msgs::BehaviorPredictions> writer(sender(), topic, qos::kEventWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 20s));
  ASSERT_TRUE(reader.waitForMatched(1, 20s));
  const msgs::BehaviorPredictions good = toMessage(sampleOf(fittedPrediction()));
  msgs::BehaviorPredictions nan_speed = good;
  nan_speed.predictions()[0].models()[0].desired_speed(std::numeric_limits<double>::quiet_NaN());
  msgs::BehaviorPredictions negative = good;
  negative.predictions()[0].models()[2].repulsion_strength(-2e9);
  msgs::BehaviorPredictions too_likely = good;
  too_likely.predictions()[0].models()[1].probability(0.99);
  too_likely.predictions()[0].models()[2].probability(0.99);
  std::vector<BehaviorPredictionsSample> accepted;
  ASSERT_TRUE(sendAndAccount(writer, reader,
                             std::vector<msgs::BehaviorPredictions>{good, nan_speed, negative, too_likely},
                             accepted));
  const ReaderStatistics st = reader.statistics();
  EXPECT_EQ(st.accepted, 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kNonFinite), 1u);
  EXPECT_EQ(st.rejections.count(RejectReason::kOutOfRange), 2u);
}

TEST(PredictionConversionValues, UnknownModelClassesAreRefused) {
  struct Spiral final : planning::MovementModel {
    [[nodiscard]] Vector3 desiredVelocity(const Vector3& p) const override { return p; }
  };
  prediction::Prediction p;
  p.behaviors.push_back({std::make_shared<Spiral>(), nullptr, 1.0});
  p.errors.push_back(0.0);
  EXPECT_THROW((void)toSample(1, p), std::invalid_argument);
  prediction::Prediction none;
  none.behaviors.push_back({std::make_shared<prediction::ConstantVelocityMovement>(Vector3(1, 0, 0)), nullptr, 1.0});
  const ObstaclePrediction s = toSample(1, none);
  ASSERT_EQ(s.models.size(), 1u);
  EXPECT_EQ(s.models[0].interaction, InteractionModelKind::kNone);
  EXPECT_EQ(toHypotheses(s).at(0).interaction, nullptr);
}

}  // namespace
}  // namespace mrnav::dds
