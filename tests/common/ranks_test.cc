#include "common/ranks.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace strider::common {
namespace {

TEST(CenteredRanks, EmptyAndSingle) {
  EXPECT_TRUE(CenteredRanks({}).empty());
  EXPECT_EQ(CenteredRanks({42.0}), std::vector<float>({0.0f}));
}

TEST(CenteredRanks, MapsRanksToMinusHalfToHalf) {
  const auto r = CenteredRanks({3.0, -1.0, 10.0, 0.5, 2.0});
  // ranks: 3 -> 3, -1 -> 0, 10 -> 4, 0.5 -> 1, 2 -> 2.
  EXPECT_EQ(r, std::vector<float>({0.25f, -0.5f, 0.5f, -0.25f, 0.0f}));
  EXPECT_EQ(CenteredRanks({5.0, 1.0}), std::vector<float>({0.5f, -0.5f}));
}

TEST(CenteredRanks, TiesAreBrokenByIndex) {
  const auto r = CenteredRanks({1.0, 1.0, 0.0, 1.0});
  // 0.0 -> rank 0; the three 1.0s -> ranks 1, 2, 3 in index order.
  const float third = static_cast<float>(1.0 / 3.0 - 0.5);
  const float two_thirds = static_cast<float>(2.0 / 3.0 - 0.5);
  EXPECT_EQ(r, std::vector<float>({third, two_thirds, -0.5f, 0.5f}));
}

TEST(CenteredRanks, ScaleInvariantAndSumsToZero) {
  std::vector<double> a, b;
  for (int i = 0; i < 101; ++i) {
    a.push_back(std::sin(i * 1.7));
    b.push_back(1000.0 * std::sin(i * 1.7) - 5.0);
  }
  const auto ra = CenteredRanks(a);
  EXPECT_EQ(ra, CenteredRanks(b));
  double sum = 0.0;
  for (float v : ra) {
    sum += v;
    EXPECT_GE(v, -0.5f);
    EXPECT_LE(v, 0.5f);
  }
  EXPECT_NEAR(sum, 0.0, 1e-5);
}

TEST(CenteredRanks, NanRanksLowest) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto r = CenteredRanks({1.0, nan, -inf, nan, 2.0});
  // nan(1) -> 0, nan(3) -> 1, -inf -> 2, 1.0 -> 3, 2.0 -> 4.
  EXPECT_EQ(r, std::vector<float>({0.25f, -0.5f, 0.0f, -0.25f, 0.5f}));
}

}  // namespace
}  // namespace strider::common
