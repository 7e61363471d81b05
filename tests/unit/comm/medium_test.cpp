/// The communication model (comm/link_impairment.hpp; its drop and delay distributions are
/// tested through the DDS link in tests/unit/dds/link_model_test.cpp) and the simulated
/// broadcast medium of the batch lab (comm/medium.hpp).

#include "comm/medium.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mrnav::comm {
namespace {

using Medium = SimulatedBroadcast<int>;

TEST(LinkImpairment, RejectsParametersOutOfRange) {
  EXPECT_THROW(LinkImpairment(-0.1, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(LinkImpairment(1.1, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(LinkImpairment(std::nan(""), 0.0, 1), std::invalid_argument);
  EXPECT_THROW(LinkImpairment(0.0, -1.0, 1), std::invalid_argument);
  EXPECT_THROW(LinkImpairment(0.0, std::numeric_limits<double>::infinity(), 1),
               std::invalid_argument);
  EXPECT_NO_THROW(LinkImpairment(1.0, 3600.0, 1));
}

TEST(LinkImpairment, StreamIsPinnedBySeed) {
  // The stream must not change with the standard library or a refactoring: a seed means the
  // same experiment everywhere (docs/links.md "Randomness").
  EXPECT_EQ(mixSeed(0, 0), 0xE220A8397B1DCDAFULL);
  LinkImpairment a(0.5, 1.0, 42);
  LinkImpairment b(0.5, 1.0, 42);
  LinkImpairment c(0.5, 1.0, 43);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const LinkDecision x = a.next();
    const LinkDecision y = b.next();
    const LinkDecision z = c.next();
    ASSERT_EQ(x.drop, y.drop);
    ASSERT_EQ(x.delay_s, y.delay_s);
    differ += (x.drop != z.drop || x.delay_s != z.delay_s) ? 1 : 0;
  }
  EXPECT_GT(differ, 100);
}

TEST(SimulatedBroadcast, CleanMediumDeliversToEveryOtherMemberAtOnce) {
  Medium m(3, 0.0, 0.0, 7);
  EXPECT_TRUE(m.broadcast(1.5, 1, 10));
  EXPECT_EQ(m.nextDue(), 1.5);
  std::vector<Medium::Delivery> out;
  m.deliverUntil(1.4999, out);
  EXPECT_TRUE(out.empty());
  m.deliverUntil(1.5, out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].receiver, 0U);
  EXPECT_EQ(out[1].receiver, 2U);
  for (const auto& d : out) {
    EXPECT_EQ(d.sender, 1U);
    EXPECT_EQ(d.message, 10);
    EXPECT_EQ(d.time, 1.5);
  }
  EXPECT_EQ(m.pending(), 0U);
  EXPECT_EQ(m.nextDue(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.stats().broadcasts, 1U);
  EXPECT_EQ(m.stats().deliveries, 2U);
}

TEST(SimulatedBroadcast, EqualDueTimesComeOutInBroadcastOrder) {
  Medium m(2, 0.0, 0.0, 7);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(m.broadcast(2.0, 0, k));
  }
  std::vector<Medium::Delivery> out;
  m.deliverUntil(2.0, out);
  ASSERT_EQ(out.size(), 5U);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(out[static_cast<std::size_t>(k)].message, k);
  }
}

TEST(SimulatedBroadcast, DropAllDeliversNothing) {
  Medium m(4, 1.0, 1.0, 3);
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(m.broadcast(0.1 * k, static_cast<std::size_t>(k % 4), k));
  }
  std::vector<Medium::Delivery> out;
  m.deliverUntil(1e9, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(m.stats().dropped, 100U);
}

TEST(SimulatedBroadcast, RandomDelaysReorderAndMatchTheModel) {
  // One sender broadcasting every 0.1 s with mean delay 1 s: many messages overtake earlier
  // ones; each message reaches both receivers at the same instant (one decision per broadcast).
  constexpr int kN = 20000;
  Medium m(3, 0.2, 1.0, 11);
  int sent = 0;
  for (int k = 0; k < kN; ++k) {
    sent += m.broadcast(0.1 * k, 2, k) ? 1 : 0;
  }
  std::vector<Medium::Delivery> out;
  m.deliverUntil(1e9, out);
  ASSERT_EQ(out.size(), 2U * static_cast<std::size_t>(sent));
  const double drop_rate = 1.0 - static_cast<double>(sent) / kN;
  EXPECT_NEAR(drop_rate, 0.2, 5.0 * std::sqrt(0.2 * 0.8 / kN));
  int reordered = 0;
  int newest = -1;
  double delay_sum = 0.0;
  for (std::size_t i = 0; i < out.size(); i += 2) {
    const auto& a = out[i];
    const auto& b = out[i + 1];
    ASSERT_EQ(a.message, b.message);
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.receiver + b.receiver, 1U);  // receivers 0 and 1, never the sender
    if (i > 0) {
      ASSERT_LE(out[i - 1].time, a.time);  // delivered in due order
    }
    reordered += a.message < newest ? 1 : 0;
    newest = std::max(newest, a.message);
    delay_sum += a.time - 0.1 * a.message;
  }
  EXPECT_GT(reordered, sent / 2);
  EXPECT_NEAR(delay_sum / sent, 1.0, 5.0 / std::sqrt(sent));
  EXPECT_NEAR(m.stats().delay_sum_s / sent, 1.0, 5.0 / std::sqrt(sent));
}

TEST(SimulatedBroadcast, SendersHaveIndependentStreams) {
  // Member k's fates depend on the seed and k only, not on what the others send.
  Medium alone(3, 0.5, 0.0, 5);
  Medium busy(3, 0.5, 0.0, 5);
  std::vector<bool> a;
  std::vector<bool> b;
  for (int k = 0; k < 200; ++k) {
    a.push_back(alone.broadcast(k, 1, k));
    (void)busy.broadcast(k, 0, k);
    b.push_back(busy.broadcast(k, 1, k));
    (void)busy.broadcast(k, 2, k);
  }
  EXPECT_EQ(a, b);
  EXPECT_THROW((void)busy.broadcast(0.0, 3, 0), std::out_of_range);
}

}  // namespace
}  // namespace mrnav::comm
