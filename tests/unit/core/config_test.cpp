#include "core/config.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace mrnav::core {
namespace {

enum class Mode { kFast, kSlow };
const char* toString(Mode m) { return m == Mode::kFast ? "fast" : "slow"; }
bool parseEnum(const std::string& s, Mode& m) {
  if (s == "fast") { m = Mode::kFast; return true; }
  if (s == "slow") { m = Mode::kSlow; return true; }
  return false;
}

struct Inner {
  double gain{2.0};  ///< positive gain
  template <class V>
  void visitFields(V& v) { v("gain", gain, "positive gain"); }
  void validate(Violations& out, const std::string& path) const {
    out.require(gain > 0, joinPath(path, "gain"), "> 0", gain);
  }
};

struct Outer {
  int count{3};
  bool enabled{true};
  std::string name{"a"};
  Vector3 offset{Vector3::Zero()};
  Mode mode{Mode::kFast};
  std::vector<double> weights{1.0, 2.0};
  Inner inner;
  std::vector<Inner> list;
  template <class V>
  void visitFields(V& v) {
    v("count", count, "count");
    v("enabled", enabled, "flag");
    v("name", name, "name");
    v("offset", offset, "offset [m]");
    v("mode", mode, "mode");
    v("weights", weights, "weights");
    v("inner", inner, "nested");
    v("list", list, "list of nested");
  }
};

TEST(Config, MissingKeysKeepDefaults) {
  const auto c = loadConfig<Outer>(YAML::Load("count: 5"));
  EXPECT_EQ(c.count, 5);
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.inner.gain, 2.0);
}

TEST(Config, LoadsEveryFieldType) {
  const auto c = loadConfig<Outer>(YAML::Load(
      "{count: 1, enabled: false, name: b, offset: [1, 2, 3], mode: slow, weights: [4],"
      " inner: {gain: 7}, list: [{gain: 1}, {gain: 2}]}"));
  EXPECT_EQ(c.count, 1);
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.name, "b");
  EXPECT_EQ(c.offset, Vector3(1, 2, 3));
  EXPECT_EQ(c.mode, Mode::kSlow);
  ASSERT_EQ(c.weights.size(), 1U);
  EXPECT_DOUBLE_EQ(c.inner.gain, 7);
  ASSERT_EQ(c.list.size(), 2U);
  EXPECT_DOUBLE_EQ(c.list[1].gain, 2);
}

TEST(Config, RejectsUnknownKeysWithDottedPath) {
  try {
    (void)loadConfig<Outer>(YAML::Load("{inner: {gian: 1}, cnt: 2}"), "planner");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 2U);
    EXPECT_NE(std::string(e.what()).find("planner.inner.gian: unknown key"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("planner.cnt: unknown key"), std::string::npos);
  }
}

TEST(Config, ReportsEveryViolationAtOnce) {
  try {
    (void)loadConfig<Outer>(YAML::Load("{count: x, offset: [1, 2], mode: medium}"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.violations().size(), 3U) << e.what();
  }
}

TEST(Config, ValidateReportsRangeViolations) {
  try {
    (void)loadConfig<Outer>(YAML::Load("{inner: {gain: -1}, list: [{gain: 3}, {gain: 0}]}"), "x");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 2U) << e.what();
    EXPECT_EQ(e.violations()[0], "x.inner.gain: must be > 0, got -1");
    EXPECT_EQ(e.violations()[1], "x.list[1].gain: must be > 0, got 0");
  }
}

TEST(Config, DescribeRoundTrips) {
  Outer c;
  c.count = 9;
  c.mode = Mode::kSlow;
  const auto text = describeConfig(c, true);
  const auto back = loadConfig<Outer>(YAML::Load(text));
  EXPECT_EQ(back.count, 9);
  EXPECT_EQ(back.mode, Mode::kSlow);
}

TEST(Config, DescribePrintsShortestRoundTripNumbers) {
  Inner c;
  c.gain = 0.1;
  EXPECT_EQ(describeConfig(c), "gain: 0.1");
  c.gain = 1.0 / 3.0;
  EXPECT_DOUBLE_EQ(loadConfig<Inner>(YAML::Load(describeConfig(c))).gain, 1.0 / 3.0);
  EXPECT_EQ(loadConfig<Inner>(YAML::Load(describeConfig(c))).gain, 1.0 / 3.0);
}

TEST(Config, MissingFileIsConfigError) {
  EXPECT_THROW((void)loadYamlFile("/nonexistent/definitely/missing.yaml"), ConfigError);
}

}  // namespace
}  // namespace mrnav::core
