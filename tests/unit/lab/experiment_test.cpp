#include "lab/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mrnav::lab {
namespace {

TEST(Statistics, PercentileIsNearestRank) {
  const std::vector<double> v{5, 1, 4, 2, 3, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(percentile(v, 50), 5);
  EXPECT_DOUBLE_EQ(percentile(v, 99), 10);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 10);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(Statistics, MeanStdSkipsUndefinedRuns) {
  const MeanStd m = meanStd({1.0, 3.0, metrics::kNotAvailable});
  EXPECT_EQ(m.count, 2U);
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_DOUBLE_EQ(m.stddev, std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(meanStd({4.0}).stddev));
}

}  // namespace
}  // namespace mrnav::lab
