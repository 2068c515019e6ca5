#include "common/noise.h"

#include <cassert>
#include <cmath>

#include <Random123/philox.h>

#include "common/detmath.h"

namespace strider::common {
namespace {

constexpr double kTwoPi = 6.28318530717958647693;  // rounds to the double nearest 2 pi
constexpr double kTwoPow53 = 9007199254740992.0;

// The 53 high bits of the 64-bit word (hi:lo).
uint64_t High53(uint32_t lo, uint32_t hi) { return ((static_cast<uint64_t>(hi) << 32) | lo) >> 11; }

}  // namespace

void NoiseSource::Fill(uint64_t generation, uint64_t index, float* out, size_t n) const {
  assert(generation < kMaxCounter && index < kMaxCounter);
  assert(n / 2 < (size_t{1} << 32));
  using Philox = r123::Philox4x32;
  const Philox philox;
  const Philox::key_type key = {{static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32)}};
  Philox::ctr_type ctr = {
      {0u, static_cast<uint32_t>(index), static_cast<uint32_t>(generation),
       static_cast<uint32_t>(((index >> 32) & 0xffffu) | (((generation >> 32) & 0xffffu) << 16))}};
  for (size_t i = 0; i < n; i += 2) {
    ctr[0] = static_cast<uint32_t>(i / 2);
    const Philox::ctr_type w = philox(ctr, key);
    const double u1 = static_cast<double>(High53(w[0], w[1]) + 1) / kTwoPow53;  // (0, 1]
    const double u2 = static_cast<double>(High53(w[2], w[3])) / kTwoPow53;      // [0, 1)
    const double radius = std::sqrt(-2.0 * DetLog(u1));
    const double theta = kTwoPi * u2;
    out[i] = static_cast<float>(radius * DetCos(theta));
    if (i + 1 < n) out[i + 1] = static_cast<float>(radius * DetSin(theta));
  }
}

}  // namespace strider::common
