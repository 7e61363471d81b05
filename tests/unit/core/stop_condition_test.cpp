#include "core/stop_condition.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace mrnav::core {
namespace {

TEST(StopCondition, DefaultNeverStops) {
  StopCondition c;
  EXPECT_FALSE(c.stopRequested());
  EXPECT_EQ(c.remaining(), std::chrono::nanoseconds::max());
}

TEST(StopCondition, DeadlinePasses) {
  const auto c = StopCondition::after(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_TRUE(c.stopRequested());
  EXPECT_EQ(c.remaining().count(), 0);
}

TEST(StopCondition, AfterSecondsTreatsNonPositiveBudgetsAsNoLimit) {
  EXPECT_EQ(StopCondition::afterSeconds(0.0).remaining(), std::chrono::nanoseconds::max());
  EXPECT_EQ(StopCondition::afterSeconds(-1.0).remaining(), std::chrono::nanoseconds::max());
  const auto c = StopCondition::afterSeconds(0.001);
  EXPECT_LE(c.remaining(), std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_TRUE(c.stopRequested());
}

TEST(StopCondition, CancelFlagComposesWithDeadline) {
  auto flag = std::make_shared<std::atomic<bool>>(false);
  const auto c = StopCondition::cancelFlag(flag) || StopCondition::after(std::chrono::hours(1));
  EXPECT_FALSE(c.stopRequested());
  flag->store(true);
  EXPECT_TRUE(c.stopRequested());
}

}  // namespace
}  // namespace mrnav::core
