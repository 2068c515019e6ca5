#include "common/philox_lanes.h"

#include <Random123/philox.h>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define STRIDER_PHILOX_AVX2 1
#endif

namespace strider::common {
namespace philox_detail {

void LanesScalar(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1,
                 PhiloxLaneWords* out) {
  const r123::Philox4x32 philox;
  const r123::Philox4x32::key_type key = {{k0, k1}};
  for (int l = 0; l < kPhiloxLanes; ++l) {
    const auto words = philox({{first + static_cast<uint32_t>(l), c1, c2, c3}}, key);
    for (int w = 0; w < 4; ++w) out->w[w][l] = words[w];
  }
}

#ifdef STRIDER_PHILOX_AVX2

bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}

namespace {

// The 32x32 -> 64 products of each 32-bit lane of x with m: (hi, lo) words.
__attribute__((target("avx2"))) inline void MulHiLo(__m256i x, __m256i m, __m256i* hi,
                                                    __m256i* lo) {
  const __m256i even = _mm256_mul_epu32(x, m);                        // lanes 0, 2, 4, 6
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(x, 32), m);  // lanes 1, 3, 5, 7
  *lo = _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xaa);
  *hi = _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xaa);
}

}  // namespace

__attribute__((target("avx2"))) void LanesAvx2(uint32_t first, uint32_t c1, uint32_t c2,
                                               uint32_t c3, uint32_t k0, uint32_t k1,
                                               PhiloxLaneWords* out) {
  __m256i x0 = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first)),
                                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  __m256i x1 = _mm256_set1_epi32(static_cast<int>(c1));
  __m256i x2 = _mm256_set1_epi32(static_cast<int>(c2));
  __m256i x3 = _mm256_set1_epi32(static_cast<int>(c3));
  const __m256i m0 = _mm256_set1_epi64x(PHILOX_M4x32_0);
  const __m256i m1 = _mm256_set1_epi64x(PHILOX_M4x32_1);
  for (int round = 0; round < 10; ++round) {  // Random123's philox4x32_R(10, ...)
    if (round > 0) {
      k0 += PHILOX_W32_0;
      k1 += PHILOX_W32_1;
    }
    __m256i hi0, lo0, hi1, lo1;
    MulHiLo(x0, m0, &hi0, &lo0);
    MulHiLo(x2, m1, &hi1, &lo1);
    x0 = _mm256_xor_si256(_mm256_xor_si256(hi1, x1), _mm256_set1_epi32(static_cast<int>(k0)));
    x1 = lo1;
    x2 = _mm256_xor_si256(_mm256_xor_si256(hi0, x3), _mm256_set1_epi32(static_cast<int>(k1)));
    x3 = lo0;
  }
  _mm256_store_si256(reinterpret_cast<__m256i*>(out->w[0]), x0);
  _mm256_store_si256(reinterpret_cast<__m256i*>(out->w[1]), x1);
  _mm256_store_si256(reinterpret_cast<__m256i*>(out->w[2]), x2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(out->w[3]), x3);
}

#else

bool HaveAvx2() { return false; }
void LanesAvx2(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1,
               PhiloxLaneWords* out) {
  LanesScalar(first, c1, c2, c3, k0, k1, out);
}

#endif

}  // namespace philox_detail

void Philox4x32Lanes(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0,
                     uint32_t k1, PhiloxLaneWords* out) {
  if (philox_detail::HaveAvx2()) {
    philox_detail::LanesAvx2(first, c1, c2, c3, k0, k1, out);
  } else {
    philox_detail::LanesScalar(first, c1, c2, c3, k0, k1, out);
  }
}

}  // namespace strider::common
