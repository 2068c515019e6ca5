// Philox4x32-10 (Random123, common/noise.h's generator) of eight consecutive
// counters at once: counter lane l = {first + l, c1, c2, c3}, one key. The
// words are exactly Random123's philox4x32 of each counter (the integer
// rounds have one result; tests/common/philox_lanes_test.cc compares every lane),
// computed with AVX2 where the CPU has it (checked once at run time) and
// lane by lane with Random123 elsewhere. The ES noise spends most of its time
// here: the coordinator regenerates every pair's noise for its update.
//
// Thread-safety: pure functions.
#pragma once

#include <cstdint>

namespace strider::common {

inline constexpr int kPhiloxLanes = 8;

// out[w][l]: word w of counter lane l.
struct PhiloxLaneWords {
  alignas(32) uint32_t w[4][kPhiloxLanes];
};

void Philox4x32Lanes(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0,
                     uint32_t k1, PhiloxLaneWords* out);

namespace philox_detail {
// The two implementations Philox4x32Lanes chooses between, for the tests.
bool HaveAvx2();
void LanesScalar(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1,
                 PhiloxLaneWords* out);
void LanesAvx2(uint32_t first, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1,
               PhiloxLaneWords* out);  // requires HaveAvx2()
}  // namespace philox_detail

}  // namespace strider::common
