// Which environment seed each ES episode runs on. Training seeds come from a
// hash of (run seed, generation, pair) into [0, 2^30); evaluation seeds are
// 2^30 + j, a disjoint held-out range that no training episode ever sees.
#pragma once

#include <cstdint>

namespace strider::common {

inline constexpr uint64_t kEvalSeedBase = uint64_t{1} << 30;

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Both members of antithetic pair `pair` of generation `generation` run here.
inline uint64_t TrainEnvSeed(uint64_t run_seed, uint64_t generation, uint64_t pair) {
  const uint64_t h = SplitMix64(SplitMix64(SplitMix64(run_seed) ^ generation) ^ pair);
  return h & (kEvalSeedBase - 1);
}

// Held-out evaluation episode j.
inline uint64_t EvalEnvSeed(uint64_t j) { return kEvalSeedBase + j; }

}  // namespace strider::common
