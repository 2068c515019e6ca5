#include "common/advantages.h"

#include <cmath>

#include <gtest/gtest.h>

namespace strider::common {
namespace {

TEST(Advantages, LambdaOneGivesDiscountedNStepReturns) {
  const std::vector<double> r = {1, 2, 3};
  const std::vector<double> v = {0.5, 0.25, 0.125};
  const auto a = ComputeAdvantages(r, v, {false, false, false}, 10.0, {.gamma = 0.9, .lambda = 1});
  // R_2 = 3 + 0.9 * 10; R_1 = 2 + 0.9 R_2; R_0 = 1 + 0.9 R_1.
  const double r2 = 3 + 0.9 * 10, r1 = 2 + 0.9 * r2, r0 = 1 + 0.9 * r1;
  EXPECT_DOUBLE_EQ(a.returns[2], r2);
  EXPECT_DOUBLE_EQ(a.returns[1], r1);
  EXPECT_DOUBLE_EQ(a.returns[0], r0);
  EXPECT_DOUBLE_EQ(a.advantages[0], r0 - 0.5);
}

TEST(Advantages, LambdaZeroIsOneStepTemporalDifference) {
  const std::vector<double> r = {1, -1};
  const std::vector<double> v = {2, 3};
  const auto a = ComputeAdvantages(r, v, {false, false}, 4.0, {.gamma = 0.5, .lambda = 0});
  EXPECT_DOUBLE_EQ(a.advantages[0], 1 + 0.5 * 3 - 2);
  EXPECT_DOUBLE_EQ(a.advantages[1], -1 + 0.5 * 4 - 3);
}

TEST(Advantages, AnEpisodeEndCutsTheBootstrapAndTheTrace) {
  const std::vector<double> r = {1, -100, 5};
  const std::vector<double> v = {0, 0, 0};
  const auto a = ComputeAdvantages(r, v, {false, true, false}, 7.0, {.gamma = 1, .lambda = 1});
  EXPECT_DOUBLE_EQ(a.returns[2], 5 + 7.0);  // the new episode bootstraps
  EXPECT_DOUBLE_EQ(a.returns[1], -100);     // nothing after the fall
  EXPECT_DOUBLE_EQ(a.returns[0], 1 - 100);
}

TEST(Advantages, NormalizeGivesMeanZeroStdOne) {
  std::vector<double> a = {1, 2, 3, 4, 10};
  NormalizeAdvantages(a);
  double m = 0, s = 0;
  for (double x : a) m += x;
  m /= 5;
  for (double x : a) s += (x - m) * (x - m);
  EXPECT_NEAR(m, 0, 1e-12);
  EXPECT_NEAR(std::sqrt(s / 5), 1, 1e-12);
  std::vector<double> flat = {3, 3, 3};
  NormalizeAdvantages(flat);
  EXPECT_EQ(flat, (std::vector<double>{3, 3, 3}));
}

}  // namespace
}  // namespace strider::common
