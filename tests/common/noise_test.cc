// NoiseSource: determinism, distribution, key separation, prefix
// consistency, and pinned bits (they must never change: a run's
// perturbations are regenerated from (seed, generation, index) everywhere).
#include "common/noise.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Random123/philox.h>
#include <gtest/gtest.h>

#include "tests/support/float_hash.h"

namespace strider::common {
namespace {

std::vector<float> Draw(uint64_t seed, uint64_t gen, uint64_t index, size_t n) {
  std::vector<float> v(n);
  NoiseSource(seed).Fill(gen, index, v.data(), n);
  return v;
}

TEST(Noise, Philox4x32KnownAnswer) {
  // Random123's kat_vectors: philox4x32 10 rounds, counter 0, key 0.
  r123::Philox4x32 philox;
  const r123::Philox4x32::ctr_type ctr = {{0, 0, 0, 0}};
  const r123::Philox4x32::key_type key = {{0, 0}};
  const auto out = philox(ctr, key);
  EXPECT_EQ(out[0], 0x6627e8d5u);
  EXPECT_EQ(out[1], 0xe169c58du);
  EXPECT_EQ(out[2], 0xbc57ac4cu);
  EXPECT_EQ(out[3], 0x9b00dbd8u);
}

TEST(Noise, SameKeySameBits) {
  const auto a = Draw(42, 3, 17, 2804);
  const auto b = Draw(42, 3, 17, 2804);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
}

TEST(Noise, PinnedBits) {
  // Pinned from this implementation: if this fails, every saved run's
  // perturbations (and so its replay) changed.
  const auto v = Draw(20240601, 7, 3, 1000);
  EXPECT_EQ(testing::Fnv1a(v), 0xd1d0fb369e3e21a0ull);
  EXPECT_EQ(v[0], 0x1.50a562p-4f);
  EXPECT_EQ(v[1], -0x1.ba9a32p-2f);
  EXPECT_EQ(v[999], -0x1.f72fbep-1f);
}

TEST(Noise, MeanAndVarianceOfAMillionDraws) {
  const size_t n = 1000000;
  const auto v = Draw(1, 0, 0, n);
  double sum = 0.0;
  double sumsq = 0.0;
  double sum4 = 0.0;
  size_t beyond2 = 0;
  for (float f : v) {
    const double x = f;
    sum += x;
    sumsq += x * x;
    sum4 += x * x * x * x;
    if (std::fabs(x) > 2.0) ++beyond2;
  }
  const double mean = sum / n;
  const double var = sumsq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(var, 1.0, 0.007);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);  // kurtosis of a normal
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.002);
}

TEST(Noise, DifferentKeysGiveUncorrelatedVectors) {
  const size_t n = 100000;
  const auto base = Draw(5, 10, 20, n);
  const std::vector<std::vector<float>> others = {
      Draw(5, 10, 21, n), Draw(5, 11, 20, n), Draw(6, 10, 20, n),
      Draw(5, 10, (uint64_t{1} << 32) - 1, n), Draw(5 + (uint64_t{1} << 32), 10, 20, n)};
  for (const auto& o : others) {
    EXPECT_NE(0, std::memcmp(base.data(), o.data(), n * sizeof(float)));
    double dot = 0.0;
    for (size_t i = 0; i < n; ++i) dot += static_cast<double>(base[i]) * o[i];
    EXPECT_LT(std::fabs(dot / n), 5.0 / std::sqrt(static_cast<double>(n)));
  }
}

TEST(Noise, OddLengthsArePrefixes) {
  const auto ten = Draw(9, 1, 2, 10);
  for (size_t n : {1u, 2u, 5u, 9u}) {
    const auto v = Draw(9, 1, 2, n);
    for (size_t i = 0; i < n; ++i) EXPECT_EQ(v[i], ten[i]) << n << " " << i;
  }
  std::vector<float> none(1, 123.0f);
  NoiseSource(9).Fill(1, 2, none.data(), 0);  // writes nothing
  EXPECT_EQ(none[0], 123.0f);
}

TEST(Noise, AnyRangeEqualsTheSameSliceOfTheWholeVector) {
  const auto whole = Draw(3, 4, 5, 10001);
  for (size_t begin : {0u, 1u, 2u, 777u, 5000u, 9999u}) {
    for (size_t n : {1u, 2u, 3u, 1000u}) {
      if (begin + n > whole.size()) continue;
      std::vector<float> part(n);
      NoiseSource(3).FillRange(4, 5, begin, part.data(), n);
      EXPECT_EQ(0, std::memcmp(part.data(), whole.data() + begin, n * sizeof(float)))
          << begin << "+" << n;
    }
  }
}

TEST(Noise, AllFinite) {
  const auto v = Draw(77, 0, 0, 1 << 20);
  for (float f : v) ASSERT_TRUE(std::isfinite(f));
}

}  // namespace
}  // namespace strider::common
