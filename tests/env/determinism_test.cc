// The same seed and actions give a bit-identical trajectory within a process,
// whatever episodes ran before in the same environment (across processes:
// tests/process/determinism_process_test.cc).
#include <cstdint>

#include <gtest/gtest.h>

#include "env/episode.h"

namespace strider::env {
namespace {

uint64_t Hash(BipedalWalker& w, uint64_t seed, ScriptedPolicyKind kind) {
  ScriptedPolicy p(kind);
  return RunEpisode(w, seed, p).trajectory_hash;
}

uint64_t FreshHash(uint64_t seed, ScriptedPolicyKind kind, bool hardcore) {
  BipedalWalker w({.hardcore = hardcore});
  return Hash(w, seed, kind);
}

// Pinned from this port on Box2D 2.3 (env/box2d.cmake), whose trajectories
// are the reference's bit for bit (parity_test, the Gymnasium side-by-side
// test). A change here means the simulation changed: every recorded result moves.
constexpr uint64_t kHeuristicNormalSeed0 = 0xcf6db728080e8defull;
constexpr uint64_t kRandomHardcoreSeed1 = 0xb8c4a3bb0edb469bull;

TEST(Determinism, GoldenHashOfSeededRollouts) {
  EXPECT_EQ(FreshHash(0, ScriptedPolicyKind::kHeuristic, false), kHeuristicNormalSeed0);
  EXPECT_EQ(FreshHash(1, ScriptedPolicyKind::kRandom, true), kRandomHardcoreSeed1);
}

TEST(Determinism, EarlierEpisodesDoNotChangeAnEpisode) {
  // The reference's reused world makes it history-dependent (SEMANTICS 14);
  // by default this port builds a new world per reset.
  for (bool hardcore : {false, true}) {
    BipedalWalker w({.hardcore = hardcore});
    Hash(w, 5, ScriptedPolicyKind::kRandom);
    Hash(w, 7, ScriptedPolicyKind::kHeuristic);
    const uint64_t after_history = Hash(w, 0, ScriptedPolicyKind::kHeuristic);
    EXPECT_EQ(after_history, FreshHash(0, ScriptedPolicyKind::kHeuristic, hardcore));
  }
}

// WorldLifetime::kReused keeps the reference's history-dependence: on
// BipedalWalker-v3, seed 0 after seeds 5 and 7 in one world differs from a
// fresh world's from its first step (measured in Gymnasium too: the
// side-by-side test, python/tests/test_gymnasium_parity.py, matches both).
// After one earlier reset it does not differ yet (SEMANTICS 14).
TEST(Determinism, AReusedWorldDependsOnItsHistoryAsTheReferencesDoes) {
  BipedalWalker w({.world = WorldLifetime::kReused});
  const uint64_t first = Hash(w, 5, ScriptedPolicyKind::kRandom);
  EXPECT_EQ(first, FreshHash(5, ScriptedPolicyKind::kRandom, false));
  EXPECT_EQ(Hash(w, 7, ScriptedPolicyKind::kRandom),
            FreshHash(7, ScriptedPolicyKind::kRandom, false));
  EXPECT_NE(Hash(w, 0, ScriptedPolicyKind::kRandom),
            FreshHash(0, ScriptedPolicyKind::kRandom, false));
}

TEST(Determinism, SameSeedTwiceInOneProcessIsBitIdentical) {
  for (uint64_t seed : {2u, 3u}) {
    EXPECT_EQ(FreshHash(seed, ScriptedPolicyKind::kRandom, false),
              FreshHash(seed, ScriptedPolicyKind::kRandom, false));
  }
}

}  // namespace
}  // namespace strider::env
