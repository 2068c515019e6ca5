// common::ReturnStats: the figures of a known set, the population (not the
// sample) deviation, the summation order kept, and no negative variance
// from rounding.
#include "common/return_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace strider::common {
namespace {

TEST(ReturnStats, SummarisesAKnownSet) {
  ReturnStats s;
  for (double r : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) s.Add(r);
  EXPECT_EQ(s.count(), 8u);
  EXPECT_DOUBLE_EQ(s.mean(), 5.0);
  EXPECT_DOUBLE_EQ(s.std(), 2.0);  // population std; the sample std would be 2.14
  EXPECT_EQ(s.min(), 2.0);
  EXPECT_EQ(s.max(), 9.0);
}

TEST(ReturnStats, IsTheSumAndSumOfSquaresInTheOrderAdded) {
  const std::vector<double> returns = {312.25, -100.125, 0.1, 287.5, 1e-3, 250.75, -12.5};
  ReturnStats s;
  double sum = 0, sq = 0;
  for (double r : returns) {
    s.Add(r);
    sum += r;
    sq += r * r;
  }
  const double n = static_cast<double>(returns.size());
  const double mean = sum / n;
  EXPECT_EQ(s.mean(), mean);  // bit for bit: the figures printed before it existed
  EXPECT_EQ(s.std(), std::sqrt(std::max(0.0, sq / n - mean * mean)));
}

TEST(ReturnStats, EqualReturnsHaveZeroDeviationNeverNaN) {
  // Ten returns of 287.3: sum_sq / n - mean^2 rounds to -1.5e-11, whose
  // square root would be NaN without the clamp at 0.
  ReturnStats s;
  double sum = 0, sq = 0;
  for (int k = 0; k < 10; ++k) {
    s.Add(287.3);
    sum += 287.3;
    sq += 287.3 * 287.3;
  }
  ASSERT_LT(sq / 10 - (sum / 10) * (sum / 10), 0.0);  // the case the clamp is for
  EXPECT_EQ(s.std(), 0.0);
}

TEST(ReturnStats, EmptyHasNoMeanAndOpenBounds) {
  const ReturnStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_TRUE(std::isnan(s.mean()));
  EXPECT_TRUE(std::isinf(s.min()) && s.min() > 0);
  EXPECT_TRUE(std::isinf(s.max()) && s.max() < 0);
}

}  // namespace
}  // namespace strider::common
