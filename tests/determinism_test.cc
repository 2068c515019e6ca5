// The same seed and actions give a bit-identical trajectory: within a process,
// across processes, and whatever episodes ran before in the same environment.
#include <cstdio>
#include <memory>
#include <string>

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

// Pinned from this port (Box2D 2.4.1 as Debian 12 ships it, -ffp-contract=off).
// A change here means the simulation changed: every recorded result moves.
constexpr uint64_t kHeuristicNormalSeed0 = 0xeb391ae4693dd80eull;
constexpr uint64_t kRandomHardcoreSeed1 = 0x48a2c1f2e9dc3048ull;

TEST(Determinism, GoldenHashOfSeededRollouts) {
  EXPECT_EQ(FreshHash(0, ScriptedPolicyKind::kHeuristic, false), kHeuristicNormalSeed0);
  EXPECT_EQ(FreshHash(1, ScriptedPolicyKind::kRandom, true), kRandomHardcoreSeed1);
}

TEST(Determinism, EarlierEpisodesDoNotChangeAnEpisode) {
  // The reference's reused world makes it history-dependent (SEMANTICS 14);
  // this port builds a new world per reset.
  for (bool hardcore : {false, true}) {
    BipedalWalker w({.hardcore = hardcore});
    Hash(w, 5, ScriptedPolicyKind::kRandom);
    Hash(w, 7, ScriptedPolicyKind::kHeuristic);
    const uint64_t after_history = Hash(w, 0, ScriptedPolicyKind::kHeuristic);
    EXPECT_EQ(after_history, FreshHash(0, ScriptedPolicyKind::kHeuristic, hardcore));
  }
}

TEST(Determinism, SameSeedTwiceInOneProcessIsBitIdentical) {
  for (uint64_t seed : {2u, 3u}) {
    EXPECT_EQ(FreshHash(seed, ScriptedPolicyKind::kRandom, false),
              FreshHash(seed, ScriptedPolicyKind::kRandom, false));
  }
}

std::string RunStrider(const std::string& args) {
  const std::string cmd = std::string(STRIDER_BINARY) + " " + args;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[512];
  while (pipe && fgets(buf, sizeof buf, pipe.get())) out += buf;
  return out;
}

TEST(Determinism, SeparateProcessesProduceTheSameHash) {
  const std::string args = "rollout --policy heuristic --seeds 0:1 --hash";
  const std::string a = RunStrider(args);
  const std::string b = RunStrider(args);
  char hex[24];
  std::snprintf(
      hex, sizeof hex, "%016llx",
      static_cast<unsigned long long>(FreshHash(0, ScriptedPolicyKind::kHeuristic, false)));
  EXPECT_NE(a.find(std::string("trajectory_hash=") + hex), std::string::npos) << a;
  EXPECT_EQ(a.substr(0, a.find("summary")), b.substr(0, b.find("summary")));
}

}  // namespace
}  // namespace strider::env
