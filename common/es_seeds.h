// The environment seed of every episode strider runs, from three disjoint
// ranges (docs/seeds.md):
//
//   training    [0, 2^30)      TrainEnvSeed: a hash of (run seed, generation,
//                              pair) for ES, of (run seed, learner, episode)
//                              for A3C; only training episodes use it.
//   validation  [2^30, 2^31)   ValidationEnvSeed(j) = 2^30 + j: the
//                              evaluations during a run (eval_return in
//                              metrics.jsonl, which checkpoint is best.pb);
//                              its upper half, SelectionEnvSeed(j) = 2^30 +
//                              2^29 + j, `strider select`'s.
//   test        [2^31, 2^32)   TestEnvSeed(j) = 2^31 + j: `strider evaluate`'s
//                              default, `strider render`'s default seed,
//                              `strider compare`'s final scores. No run ever
//                              sees them, so a score on them is honest.
//
// Seeds from 2^32 on belong to no range (and no run uses them either).
#pragma once

#include <cstdint>

#include "base/enum_names.h"

namespace strider::common {

inline constexpr uint64_t kValidationSeedBase = uint64_t{1} << 30;
inline constexpr uint64_t kTestSeedBase = uint64_t{1} << 31;
inline constexpr uint64_t kTestSeedEnd = uint64_t{1} << 32;

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Both members of antithetic pair `pair` of generation `generation` run here
// (A3C: learner `generation`'s episode `pair`).
inline uint64_t TrainEnvSeed(uint64_t run_seed, uint64_t generation, uint64_t pair) {
  const uint64_t h = SplitMix64(SplitMix64(SplitMix64(run_seed) ^ generation) ^ pair);
  return h & (kValidationSeedBase - 1);
}

// Terrain `terrain` of antithetic pair `pair` (ES with episodes_per_candidate
// > 1): terrain 0 is TrainEnvSeed's, so one terrain per candidate is the run
// it always was; the others are further hashes of it.
inline uint64_t TrainEnvSeed(uint64_t run_seed, uint64_t generation, uint64_t pair,
                             uint64_t terrain) {
  const uint64_t first = TrainEnvSeed(run_seed, generation, pair);
  if (terrain == 0) return first;
  return SplitMix64(SplitMix64(first ^ 0x7465727261696e00ull) ^ terrain) &
         (kValidationSeedBase - 1);
}

// Validation episode j (j < 2^30): the evaluations during a run.
inline uint64_t ValidationEnvSeed(uint64_t j) { return kValidationSeedBase + j; }

// Selection episode j (j < 2^29): `strider select`'s default seeds, the upper
// half of the validation range, which no run's own evaluations reach
// (eval_episodes is at most 100,000), so that a checkpoint picked on them is
// not picked on the noise that chose best.pb as well.
inline constexpr uint64_t kSelectionSeedBase = kValidationSeedBase + (uint64_t{1} << 29);
inline uint64_t SelectionEnvSeed(uint64_t j) { return kSelectionSeedBase + j; }

// Test episode j (j < 2^31): what a run's result is reported on.
inline uint64_t TestEnvSeed(uint64_t j) { return kTestSeedBase + j; }

// The three ranges, and the seeds beyond them.
enum class SeedSet { kTraining, kValidation, kTest, kUnassigned };
inline constexpr SeedSet kSeedSets[] = {SeedSet::kTraining, SeedSet::kValidation, SeedSet::kTest,
                                        SeedSet::kUnassigned};

inline SeedSet SeedSetOf(uint64_t seed) {
  if (seed < kValidationSeedBase) return SeedSet::kTraining;
  if (seed < kTestSeedBase) return SeedSet::kValidation;
  if (seed < kTestSeedEnd) return SeedSet::kTest;
  return SeedSet::kUnassigned;
}

// "training [0, 2^30)", "validation [2^30, 2^31)", "test [2^31, 2^32)", "unassigned [2^32, 2^64)".
inline const char* SeedSetName(SeedSet set) {
  static constexpr EnumName<SeedSet> kNames[] = {
      {SeedSet::kTraining, "training [0, 2^30)"},
      {SeedSet::kValidation, "validation [2^30, 2^31)"},
      {SeedSet::kTest, "test [2^31, 2^32)"},
  };
  return NameOf(kNames, set, "unassigned [2^32, 2^64)");
}

}  // namespace strider::common
