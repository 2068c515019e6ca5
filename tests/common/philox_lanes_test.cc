// common/philox_lanes: both implementations give, lane by lane, Random123's
// philox4x32 words, including where the first counter word wraps past 2^32.
#include "common/philox_lanes.h"

#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <random>

namespace strider::common {
namespace {

void ExpectRandom123(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0,
                     uint32_t k1, const PhiloxLaneWords& got) {
  const r123::Philox4x32 philox;
  for (int l = 0; l < kPhiloxLanes; ++l) {
    const auto want = philox({{first + static_cast<uint32_t>(l), c1, c2, c3}}, {{k0, k1}});
    for (int w = 0; w < 4; ++w) ASSERT_EQ(got.w[w][l], want[w]) << "lane " << l << " word " << w;
  }
}

TEST(PhiloxLanes, EveryLaneIsRandom123sWords) {
  std::mt19937 mt(5);
  auto rng = [&mt] { return static_cast<uint32_t>(mt()); };
  for (int trial = 0; trial < 2000; ++trial) {
    uint32_t first = rng(), c1 = rng(), c2 = rng(), c3 = trial % 3 == 0 ? 0u : rng();
    const uint32_t k0 = rng(), k1 = rng();
    if (trial % 10 == 0) first = 0xfffffffcu;  // the lanes wrap to 0, 1, ...
    PhiloxLaneWords scalar, chosen;
    philox_detail::LanesScalar(first, c1, c2, c3, k0, k1, &scalar);
    ExpectRandom123(first, c1, c2, c3, k0, k1, scalar);
    Philox4x32Lanes(first, c1, c2, c3, k0, k1, &chosen);
    ExpectRandom123(first, c1, c2, c3, k0, k1, chosen);
    if (philox_detail::HaveAvx2()) {
      PhiloxLaneWords avx2;
      philox_detail::LanesAvx2(first, c1, c2, c3, k0, k1, &avx2);
      ExpectRandom123(first, c1, c2, c3, k0, k1, avx2);
    }
  }
}

TEST(PhiloxLanes, Avx2PathRunsHere) {
  if (!philox_detail::HaveAvx2()) GTEST_SKIP() << "this CPU has no AVX2: only the scalar path ran";
  SUCCEED();
}

}  // namespace
}  // namespace strider::common
