// DetLog/DetExp/DetCos/DetSin/DetTanh against libm over many points (libm is
// only the reference here; the functions under test must never call it).
#include "common/detmath.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace strider::common {
namespace {

constexpr double kPi = 3.14159265358979323846;

double RelErr(double got, double want) {
  if (got == want) return 0.0;
  return std::fabs(got - want) / std::fabs(want);
}

int64_t FloatUlpDiff(float a, float b) {
  int32_t ia = 0;
  int32_t ib = 0;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  // Map to a monotonic integer line.
  const int64_t la = ia < 0 ? -static_cast<int64_t>(ia & 0x7fffffff) : ia;
  const int64_t lb = ib < 0 ? -static_cast<int64_t>(ib & 0x7fffffff) : ib;
  return la > lb ? la - lb : lb - la;
}

TEST(DetMath, LogMatchesLibmOverAllExponents) {
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> mant(1.0, 2.0);
  std::uniform_int_distribution<int> expo(-1074, 1023);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = std::ldexp(mant(gen), expo(gen));
    if (x == 0.0 || std::isinf(x)) continue;
    worst = std::max(worst, RelErr(DetLog(x), std::log(x)));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(DetMath, LogNearOneKeepsRelativeAccuracy) {
  double worst = 0.0;
  for (int k = -200000; k <= 200000; ++k) {
    const double x = 1.0 + k * 1e-7;
    worst = std::max(worst, RelErr(DetLog(x), std::log(x)));
    const double y = 1.0 + k * 1e-15;
    worst = std::max(worst, RelErr(DetLog(y), std::log(y)));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(DetLog(1.0), 0.0);
}

TEST(DetMath, LogSpecialValues) {
  EXPECT_EQ(DetLog(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(DetLog(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(DetLog(-1.0)));
  EXPECT_TRUE(std::isnan(DetLog(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_LE(RelErr(DetLog(std::numeric_limits<double>::denorm_min()),
                   std::log(std::numeric_limits<double>::denorm_min())),
            1e-12);
}

TEST(DetMath, ExpMatchesLibm) {
  std::mt19937_64 gen(2);
  std::uniform_real_distribution<double> wide(-745.0, 709.7);
  std::uniform_real_distribution<double> narrow(-2.0, 2.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = wide(gen);
    const double want = std::exp(x);
    // Subnormal results carry fewer significant bits; compare those absolutely.
    if (want < std::numeric_limits<double>::min()) {
      EXPECT_LE(std::fabs(DetExp(x) - want), 2 * std::numeric_limits<double>::denorm_min()) << x;
      continue;
    }
    worst = std::max(worst, RelErr(DetExp(x), want));
    const double y = narrow(gen);
    worst = std::max(worst, RelErr(DetExp(y), std::exp(y)));
    const double z = y * 1e-9;
    worst = std::max(worst, RelErr(DetExp(z), std::exp(z)));
  }
  EXPECT_LE(worst, 1e-12);
}

// The bits of DetExp over its whole range, pinned: a change in how it
// computes must not change one result (the noise, the policies and every
// recorded run depend on them). Includes the exponents where the final
// scaling goes from normal to subnormal results.
TEST(DetMath, ExpBitsArePinned) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](double x) { h = (h ^ std::bit_cast<uint64_t>(DetExp(x))) * 1099511628211ull; };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> any(-746.0, 710.0), small(-20.0, 20.0);
  for (int i = 0; i < 200000; ++i) {
    mix(any(rng));
    mix(small(rng));
  }
  for (int k : {-1075, -1074, -1023, -1022, -1021, -1020, 1021, 1022, 1023}) {
    const double x = k * 0.6931471805599453;
    for (double d : {-0.4, -0.3466, -1e-9, 0.0, 1e-9, 0.3466, 0.4}) mix(x + d);
  }
  EXPECT_EQ(h, 15108103371314043781ull);  // recorded with the ldexp-only version
}

TEST(DetMath, ExpSpecialValues) {
  EXPECT_EQ(DetExp(0.0), 1.0);
  EXPECT_EQ(DetExp(710.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(DetExp(-746.0), 0.0);
  EXPECT_EQ(DetExp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(DetExp(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(DetExp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_LE(RelErr(DetExp(709.78), std::exp(709.78)), 1e-12);
}

TEST(DetMath, CosAndSinMatchLibmOnZeroToTwoPi) {
  double worst = 0.0;
  const int kN = 1000000;
  for (int k = 0; k <= kN; ++k) {
    const double x = 2.0 * kPi * k / kN;
    worst = std::max(worst, RelErr(DetCos(x), std::cos(x)));
    worst = std::max(worst, RelErr(DetSin(x), std::sin(x)));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(DetMath, CosAndSinKeepRelativeAccuracyNearTheirZeros) {
  // The doubles around each multiple of pi/2 in [0, 2 pi], where the result
  // is tiny and only an accurate reduction keeps its relative error small.
  double worst = 0.0;
  for (int q = 0; q <= 4; ++q) {
    double x = q * (kPi / 2);
    for (int s = 0; s < 200; ++s) x = std::nextafter(x, 0.0);
    for (int s = 0; s < 400; ++s, x = std::nextafter(x, 10.0)) {
      if (x < 0.0) continue;
      worst = std::max(worst, RelErr(DetCos(x), std::cos(x)));
      worst = std::max(worst, RelErr(DetSin(x), std::sin(x)));
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(DetMath, CosAndSinOnWiderRange) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> d(-kDetTrigMaxArg, kDetTrigMaxArg);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = d(gen);
    worst = std::max(worst, RelErr(DetCos(x), std::cos(x)));
    worst = std::max(worst, RelErr(DetSin(x), std::sin(x)));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(DetCos(0.0), 1.0);
  EXPECT_EQ(DetSin(0.0), 0.0);
  EXPECT_TRUE(std::isnan(DetCos(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(DetSin(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(DetCos(2 * kDetTrigMaxArg)));
}

TEST(DetMath, TanhWithinTwoFloatUlpOfLibm) {
  int64_t worst = 0;
  // Every 101st float in [0, 12] by bit pattern (tiny, cancelling and
  // saturated ranges alike), both signs.
  for (uint32_t bits = 0; bits <= 0x41400000u; bits += 101) {
    float x = 0.0f;
    std::memcpy(&x, &bits, 4);
    for (float sx : {x, -x}) {
      const float want = static_cast<float>(std::tanh(static_cast<double>(sx)));
      worst = std::max(worst, FloatUlpDiff(DetTanh(sx), want));
    }
  }
  EXPECT_LE(worst, 2);
}

TEST(DetMath, TanhSpecialValues) {
  EXPECT_EQ(DetTanh(0.0f), 0.0f);
  EXPECT_TRUE(std::signbit(DetTanh(-0.0f)));
  EXPECT_EQ(DetTanh(10.0f), 1.0f);
  EXPECT_EQ(DetTanh(-1e30f), -1.0f);
  EXPECT_EQ(DetTanh(std::numeric_limits<float>::infinity()), 1.0f);
  EXPECT_EQ(DetTanh(-std::numeric_limits<float>::infinity()), -1.0f);
  EXPECT_TRUE(std::isnan(DetTanh(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(DetTanh(1e-30f), 1e-30f);
  EXPECT_EQ(DetTanh(std::numeric_limits<float>::denorm_min()),
            std::numeric_limits<float>::denorm_min());
  // Odd symmetry is exact.
  for (float x : {1e-4f, 0.1f, 0.5f, 1.0f, 3.0f, 9.0f}) EXPECT_EQ(DetTanh(-x), -DetTanh(x));
}

}  // namespace
}  // namespace strider::common
