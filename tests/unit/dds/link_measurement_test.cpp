#include "dds/link_measurement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace mrnav::dds {
namespace {

TEST(LinkMeasurement, CountsLossDuplicatesAndOvertakenArrivals) {
  // Sent 0..9; 3 and 7 lost; 5 arrives after 6 and 8; 2 arrives twice.
  const std::vector<ProbeArrival> arrivals = {{0, 0.1}, {1, 0.2}, {2, 0.3}, {2, 0.3}, {4, 0.4},
                                              {6, 0.5}, {8, 0.6}, {5, 0.7}, {9, 0.8}};
  const LinkMeasurement m = summarize(10, arrivals);
  EXPECT_EQ(m.sent, 10u);
  EXPECT_EQ(m.received, 8u);
  EXPECT_EQ(m.duplicates, 1u);
  EXPECT_EQ(m.reordered, 1u);
  EXPECT_DOUBLE_EQ(m.drop_rate, 0.2);
  EXPECT_NEAR(m.delay_mean_s, (0.1 + 0.2 + 0.3 + 0.4 + 0.5 + 0.6 + 0.7 + 0.8) / 8, 1e-12);
  EXPECT_DOUBLE_EQ(m.delay_p50_s, 0.4);
  EXPECT_DOUBLE_EQ(m.delay_p99_s, 0.8);
  EXPECT_DOUBLE_EQ(m.delay_min_s, 0.1);
  EXPECT_DOUBLE_EQ(m.delay_max_s, 0.8);
}

TEST(LinkMeasurement, NothingReceived) {
  const LinkMeasurement m = summarize(5, {});
  EXPECT_EQ(m.received, 0u);
  EXPECT_DOUBLE_EQ(m.drop_rate, 1.0);
}

TEST(LinkExpectation, ExponentialQuantilesAndOvertakingBias) {
  const LinkExpectation e = expectMeasurement(0.25, 0.02, 2000, 1500, 0.12);
  EXPECT_NEAR(e.delay_p50_s, 0.02 * std::log(2.0), 1e-15);
  EXPECT_NEAR(e.delay_p99_s, 0.02 * std::log(100.0), 1e-15);
  EXPECT_NEAR(e.drop_rate_sigma, std::sqrt(e.drop_rate * (1 - e.drop_rate) / 2000), 1e-12);
  // spacing = 6 delta: (1 - kappa) e^-6 / (2 (1 - e^-6)).
  const double r = std::exp(-6.0);
  EXPECT_NEAR(e.overtaken_discard, 0.75 * 0.5 * r / (1 - r), 1e-12);
  EXPECT_NEAR(e.drop_rate, 0.25 + 0.75 * e.overtaken_discard, 1e-12);
  const LinkExpectation clean = expectMeasurement(0.0, 0.0, 1000, 1000, 0.001);
  EXPECT_DOUBLE_EQ(clean.drop_rate, 0.0);
  EXPECT_NEAR(clean.drop_rate_sigma, 1.0 / 1000, 1e-12);
}

TEST(LinkCheck, AcceptsSimulatedModelAndRejectsAWrongOne) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::exponential_distribution<double> delay(1.0 / 0.02);
  std::vector<ProbeArrival> arrivals;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    if (u(rng) >= 0.25) {
      arrivals.push_back({i, delay(rng)});
    }
  }
  // Arrival order = order of arrival time for probes 2 ms apart.
  std::vector<std::pair<double, ProbeArrival>> timed;
  for (const auto& a : arrivals) {
    timed.emplace_back(0.002 * static_cast<double>(a.seq) + a.delay_s, a);
  }
  std::sort(timed.begin(), timed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  arrivals.clear();
  for (const auto& t : timed) {
    arrivals.push_back(t.second);
  }
  const LinkMeasurement m = summarize(4000, arrivals);
  EXPECT_GT(m.reordered, 0u);
  const LinkExpectation right = expectMeasurement(0.25, 0.02, 4000, m.received, 0.0);
  EXPECT_TRUE(checkMeasurement(m, right, 5.0, 0.0, true).empty());
  const LinkExpectation wrong = expectMeasurement(0.4, 0.05, 4000, m.received, 0.0);
  EXPECT_GE(checkMeasurement(m, wrong, 5.0, 0.0, true).size(), 3u);
}

}  // namespace
}  // namespace mrnav::dds
