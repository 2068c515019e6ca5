// EsGradient: the formula on a small case, convergence with Adam on a toy
// objective, and bit-identical (and pinned) results across runs.
#include "common/es.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/float_hash.h"

#include "common/adam.h"
#include "common/ranks.h"

namespace strider::common {
namespace {

constexpr int kDim = 20;

std::vector<float> Target() {
  std::vector<float> t(kDim);
  for (int i = 0; i < kDim; ++i) t[i] = std::sin(1.3f * static_cast<float>(i)) * 1.5f;
  return t;
}

double Objective(const std::vector<float>& x, const std::vector<float>& target) {
  double d = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double e = static_cast<double>(x[i]) - target[i];
    d += e * e;
  }
  return -d;
}

double Distance(const std::vector<float>& x, const std::vector<float>& target) {
  return std::sqrt(-Objective(x, target));
}

// One ES run: returns the final parameters; distances[g] after generation g.
std::vector<float> RunEs(int generations, int pairs, std::vector<double>* distances) {
  const NoiseSource noise(99);
  const EsOptions o{.sigma = 0.02, .l2_coeff = 0.0};
  const auto target = Target();
  std::vector<float> theta(kDim, 0.0f);
  Adam adam(kDim, AdamOptions{.step_size = 0.01});
  std::vector<float> eps(kDim), x(kDim);
  for (int g = 0; g < generations; ++g) {
    std::vector<double> pos, neg;
    for (int i = 0; i < pairs; ++i) {
      noise.Fill(static_cast<uint64_t>(g), static_cast<uint64_t>(i), eps.data(), eps.size());
      for (int j = 0; j < kDim; ++j) x[j] = static_cast<float>(theta[j] + o.sigma * eps[j]);
      pos.push_back(Objective(x, target));
      for (int j = 0; j < kDim; ++j) x[j] = static_cast<float>(theta[j] - o.sigma * eps[j]);
      neg.push_back(Objective(x, target));
    }
    adam.Step(EsGradient(noise, static_cast<uint64_t>(g), pos, neg, theta, o), theta);
    if (distances != nullptr) distances->push_back(Distance(theta, target));
  }
  return theta;
}

TEST(EsGradient, MatchesTheFormulaOnASmallCase) {
  const NoiseSource noise(5);
  const std::vector<double> pos = {1.0, 5.0, -2.0};
  const std::vector<double> neg = {0.0, 3.0, 7.0};
  const std::vector<float> theta = {0.5f, -1.0f, 2.0f, 0.0f, 0.25f};
  const EsOptions o{.sigma = 0.1, .l2_coeff = 0.01};
  const auto grad = EsGradient(noise, 12, pos, neg, theta, o);
  ASSERT_EQ(grad.size(), theta.size());
  const auto r = CenteredRanks({1.0, 5.0, -2.0, 0.0, 3.0, 7.0});
  std::vector<double> want(theta.size(), 0.0);
  std::vector<float> eps(theta.size());
  for (size_t i = 0; i < 3; ++i) {
    noise.Fill(12, i, eps.data(), eps.size());
    for (size_t j = 0; j < theta.size(); ++j) {
      want[j] += (static_cast<double>(r[i]) - r[3 + i]) * eps[j];
    }
  }
  for (size_t j = 0; j < theta.size(); ++j) {
    EXPECT_DOUBLE_EQ(grad[j], -want[j] / 6.0 + 0.01 * theta[j]) << j;
  }
}

TEST(EsGradient, OnePairWithTiedReturnsAndWeightDecay) {
  // n = 1, equal returns: ties by index put pos (rank -0.5) below neg (+0.5),
  // so w = -1 and g = -eps / 2; the result is -g + l2 * theta.
  const NoiseSource noise(5);
  const std::vector<float> theta = {1.0f, -2.0f};
  const auto grad = EsGradient(noise, 0, {1.0}, {1.0}, theta, EsOptions{.l2_coeff = 0.5});
  std::vector<float> eps(2);
  noise.Fill(0, 0, eps.data(), 2);
  EXPECT_DOUBLE_EQ(grad[0], eps[0] / 2.0 + 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(grad[1], eps[1] / 2.0 + 0.5 * -2.0);
}

TEST(EsGradient, EsWithAdamConvergesOnAToyObjective) {
  std::vector<double> d;
  RunEs(300, 50, &d);  // reaches ~1/8000 of the start here: a wide margin
  const double start = Distance(std::vector<float>(kDim, 0.0f), Target());
  EXPECT_LT(d.back(), start / 10.0) << "start " << start << " end " << d.back();
}

TEST(EsGradient, TwoRunsGiveIdenticalBits) {
  const auto a = RunEs(100, 30, nullptr);
  const auto b = RunEs(100, 30, nullptr);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
  // Pinned from this implementation: the same bits on every x86-64 machine.
  EXPECT_EQ(testing::Fnv1a(a), 0x58e501b954fac1ddull);
}

}  // namespace
}  // namespace strider::common

namespace strider::common {
namespace {

TEST(EsGradient, ThreadCountDoesNotChangeABit) {
  const NoiseSource noise(77);
  std::vector<double> pos(40), neg(40);
  for (size_t i = 0; i < pos.size(); ++i) {
    pos[i] = std::sin(static_cast<double>(i));
    neg[i] = std::cos(static_cast<double>(i) * 1.3);
  }
  std::vector<float> theta(10064);
  for (size_t j = 0; j < theta.size(); ++j) theta[j] = static_cast<float>(j % 17) * 0.01f;
  const auto one = EsGradient(noise, 5, pos, neg, theta, EsOptions{.threads = 1});
  for (int t : {2, 3, 8}) {
    const auto many = EsGradient(noise, 5, pos, neg, theta, EsOptions{.threads = t});
    ASSERT_EQ(many.size(), one.size());
    EXPECT_EQ(0, std::memcmp(many.data(), one.data(), one.size() * sizeof(double))) << t;
  }
}

}  // namespace
}  // namespace strider::common
