#include "dds/clock.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace mrnav::dds {
namespace {

using namespace std::chrono_literals;

TEST(ManualClock, NeverRunsBackwards) {
  ManualClock c(5.0);
  EXPECT_DOUBLE_EQ(c.now(), 5.0);
  c.set(3.0);
  EXPECT_DOUBLE_EQ(c.now(), 5.0);
  c.advance(1.5);
  EXPECT_DOUBLE_EQ(c.now(), 6.5);
  c.advance(-2.0);
  EXPECT_DOUBLE_EQ(c.now(), 6.5);
  EXPECT_EQ(c.source(), TimeSource::kSim);
}

TEST(ManualClock, WaitUntilWakesWhenTimeIsSet) {
  ManualClock c(0.0);
  std::thread t([&] {
    std::this_thread::sleep_for(10ms);
    c.set(2.0);
  });
  EXPECT_TRUE(c.waitUntil(1.0, 10s));
  t.join();
  EXPECT_FALSE(c.waitUntil(3.0, 1ms));
}

TEST(WallClock, IsPosixTime) {
  WallClock c;
  EXPECT_GT(c.now(), 1.6e9);
  EXPECT_EQ(c.source(), TimeSource::kWall);
  const double t = c.now();
  EXPECT_TRUE(c.waitUntil(t + 0.005, 1s));
  EXPECT_FALSE(c.waitUntil(t + 100.0, 1ms));
}

}  // namespace
}  // namespace mrnav::dds
