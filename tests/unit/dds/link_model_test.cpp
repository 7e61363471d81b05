#include "dds/link_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/config.hpp"

namespace mrnav::dds {
namespace {

using Properties = std::map<std::string, std::string>;

TEST(LinkModel, NoLinkPropertyMeansCleanLink) {
  EXPECT_FALSE(parseLinkModel({}, 0).has_value());
  EXPECT_FALSE(parseLinkModel({{"fastdds.push_mode", "true"}}, 0).has_value());
}

TEST(LinkModel, ParsesEveryProperty) {
  const auto m = parseLinkModel({{link_property::kDropProbability, "0.25"},
                                 {link_property::kDelayMean, "1.5"},
                                 {link_property::kSeed, "42"},
                                 {link_property::kImpairDiscovery, "true"},
                                 {link_property::kMaxPending, "77"}},
                                3);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->drop_probability, 0.25);
  EXPECT_DOUBLE_EQ(m->delay_mean_s, 1.5);
  EXPECT_EQ(m->seed, mixSeed(42, 3));
  EXPECT_TRUE(m->impair_discovery);
  EXPECT_EQ(m->max_pending, 77u);
}

TEST(LinkModel, DefaultsApplyToMissingProperties) {
  const auto m = parseLinkModel({{link_property::kDropProbability, "0.1"}}, 0);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->delay_mean_s, 0.0);
  EXPECT_FALSE(m->impair_discovery);
  EXPECT_EQ(m->max_pending, 100000u);
}

TEST(LinkModel, ReportsEveryViolationAtOnce) {
  try {
    (void)parseLinkModel({{link_property::kDropProbability, "1.5"},
                          {link_property::kDelayMean, "abc"},
                          {link_property::kSeed, "-1"},
                          {link_property::kImpairDiscovery, "yes"},
                          {"mrnav.link.delay_mean", "1"}},
                         0);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.violations().size(), 5u);
  }
}

TEST(LinkModel, RejectsNonFiniteAndNegativeValues) {
  EXPECT_THROW((void)parseLinkModel({{link_property::kDelayMean, "inf"}}, 0), core::ConfigError);
  EXPECT_THROW((void)parseLinkModel({{link_property::kDelayMean, "-0.1"}}, 0), core::ConfigError);
  EXPECT_THROW((void)parseLinkModel({{link_property::kDropProbability, "nan"}}, 0),
               core::ConfigError);
  EXPECT_THROW((void)parseLinkModel({{link_property::kMaxPending, "0"}}, 0), core::ConfigError);
}

TEST(LinkModel, SaltGivesIndependentSeeds) {
  EXPECT_NE(mixSeed(1, 0), mixSeed(1, 1));
  EXPECT_NE(mixSeed(1, 1), mixSeed(2, 1));
  EXPECT_EQ(mixSeed(7, 9), mixSeed(7, 9));
}

TEST(LinkImpairment, SameSeedSameDecisions) {
  LinkModel model;
  model.drop_probability = 0.3;
  model.delay_mean_s = 0.5;
  model.seed = 1234;
  LinkImpairment a(model);
  LinkImpairment b(model);
  for (int i = 0; i < 1000; ++i) {
    const LinkDecision x = a.next();
    const LinkDecision y = b.next();
    ASSERT_EQ(x.drop, y.drop);
    ASSERT_EQ(x.delay_s, y.delay_s);
  }
}

TEST(LinkImpairment, MatchesBernoulliDropAndExponentialDelay) {
  LinkModel model;
  model.drop_probability = 0.25;
  model.delay_mean_s = 1.0;
  model.seed = 99;
  LinkImpairment link(model);
  constexpr int kN = 200000;
  int dropped = 0;
  double sum = 0.0;
  double sum_sq = 0.0;
  int kept = 0;
  int above_ln100 = 0;
  for (int i = 0; i < kN; ++i) {
    const LinkDecision d = link.next();
    if (d.drop) {
      ++dropped;
      continue;
    }
    ASSERT_GE(d.delay_s, 0.0);
    ++kept;
    sum += d.delay_s;
    sum_sq += d.delay_s * d.delay_s;
    above_ln100 += d.delay_s > std::log(100.0) ? 1 : 0;
  }
  const double p = static_cast<double>(dropped) / kN;
  EXPECT_NEAR(p, 0.25, 5.0 * std::sqrt(0.25 * 0.75 / kN));
  const double mean = sum / kept;
  EXPECT_NEAR(mean, 1.0, 5.0 / std::sqrt(kept));
  // Exp(1): variance 1, P(X > ln 100) = 0.01.
  EXPECT_NEAR(sum_sq / kept - mean * mean, 1.0, 0.05);
  EXPECT_NEAR(static_cast<double>(above_ln100) / kept, 0.01, 5.0 * std::sqrt(0.0099 / kept));
}

TEST(LinkImpairment, ZeroParametersNeverDropNorDelay) {
  LinkModel model;
  LinkImpairment link(model);
  for (int i = 0; i < 1000; ++i) {
    const LinkDecision d = link.next();
    EXPECT_FALSE(d.drop);
    EXPECT_EQ(d.delay_s, 0.0);
  }
}

TEST(LinkCounters, SnapshotSumsDelays) {
  LinkCounters c;
  c.addDatagram();
  c.addDelayed(0.25);
  c.addDelayed(0.5);
  c.addDropped();
  const LinkStatistics s = c.snapshot();
  EXPECT_EQ(s.datagrams, 1u);
  EXPECT_EQ(s.delayed, 2u);
  EXPECT_EQ(s.dropped, 1u);
  EXPECT_NEAR(s.delay_sum_s, 0.75, 1e-9);
}

}  // namespace
}  // namespace mrnav::dds
