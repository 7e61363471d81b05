#include "planning/dsht/detection_frames.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mrnav::planning::dsht {
namespace {

const RobotId kSelf{0};
const RobotId kMate{1};

geometry::AlignedBox cubeAt(const Vector3& p) {
  return geometry::AlignedBox::fromCenterSize(p, Vector3::Constant(0.2));
}

HyperplaneTrajectories book(double rate) {
  DshtConfig config;
  config.detection_rate = rate;
  return HyperplaneTrajectories(kSelf, config, 0.0);
}

/// Publishes both robots' shapes at stamp k / 50 s, robot 1 moving along x.
void publish(DetectionFrames& frames, int k, bool with_mate = true) {
  const double t = k / 50.0;
  frames.add(t, kSelf, Vector3(0, 0, 1), cubeAt(Vector3(0, 0, 1)));
  if (with_mate) {
    const Vector3 p(2.0 + 0.01 * k, 0, 1);
    frames.add(t, kMate, p, cubeAt(p));
  }
}

TEST(DshtDetectionFrames, EveryKthPublicationIsAFrame) {
  DetectionFrames frames(kSelf, 50.0, 10.0);
  EXPECT_EQ(frames.stride(), 5);
  EXPECT_DOUBLE_EQ(frames.rate(), 10.0);
  EXPECT_EQ(DetectionFrames(kSelf, 50.0, 30.0).stride(), 2);
  EXPECT_EQ(DetectionFrames(kSelf, 50.0, 200.0).stride(), 1);
}

TEST(DshtDetectionFrames, FeedsCompleteFramesOnlyInOrder) {
  DetectionFrames frames(kSelf, 50.0, 10.0);
  HyperplaneTrajectories b = book(frames.rate());
  for (int k = 0; k <= 10; ++k) {
    publish(frames, k);
  }
  // Publications 0, 5 and 10 are frames; frame 10 is not complete until a later one arrives.
  EXPECT_EQ(frames.feed(b), 2);
  EXPECT_EQ(frames.feed(b), 0);
  const std::vector<PlaneRun> runs = b.runs(kMate);
  ASSERT_FALSE(runs.empty());
  EXPECT_DOUBLE_EQ(runs.front().first_time, 0.0);
  EXPECT_DOUBLE_EQ(runs.back().last_time, 0.1);
  publish(frames, 15);
  EXPECT_EQ(frames.feed(b), 1);
  EXPECT_DOUBLE_EQ(b.runs(kMate).back().last_time, 0.2);
}

TEST(DshtDetectionFrames, IgnoresFramesAlreadyFedAndOffClockStamps) {
  DetectionFrames frames(kSelf, 50.0, 10.0);
  HyperplaneTrajectories b = book(frames.rate());
  publish(frames, 0);
  publish(frames, 5);
  publish(frames, 10);
  EXPECT_EQ(frames.feed(b), 2);
  publish(frames, 0);  // late sample of a frame already fed
  frames.add(0.013, kMate, Vector3(2, 0, 1), cubeAt(Vector3(2, 0, 1)));  // not a publication stamp
  publish(frames, 15);
  EXPECT_EQ(frames.feed(b), 1);
  EXPECT_EQ(b.stats().samples_rejected, 0U);
}

TEST(DshtDetectionFrames, AMissingTeammateSampleIsAGap) {
  DetectionFrames frames(kSelf, 50.0, 10.0);
  HyperplaneTrajectories b = book(frames.rate());
  publish(frames, 0);
  publish(frames, 5, false);  // the teammate's sample of frame 1 was lost
  publish(frames, 10);
  publish(frames, 15);
  EXPECT_EQ(frames.feed(b), 3);
  EXPECT_EQ(b.stats().gaps, 1U);
}

TEST(DshtDetectionFrames, RejectsBadRates) {
  EXPECT_THROW(DetectionFrames(kSelf, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(DetectionFrames(kSelf, 50.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace mrnav::planning::dsht
