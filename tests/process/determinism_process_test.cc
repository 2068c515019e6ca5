// The same seed gives a bit-identical trajectory across processes: two
// `strider rollout --hash` runs print the same hashes, the one an episode in
// this process gives (within a process: tests/env/determinism_test.cc).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "env/episode.h"
#include "tests/support/process.h"

namespace strider::env {
namespace {

uint64_t FreshHash(uint64_t seed, ScriptedPolicyKind kind, bool hardcore) {
  BipedalWalker w({.hardcore = hardcore});
  ScriptedPolicy p(kind);
  return RunEpisode(w, seed, p).trajectory_hash;
}

std::string RunStrider(const std::string& args) {
  return strider::testing::RunStriderCommand(args).out;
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
