// Every episode of the reference's episode statistics, exactly: the zero and
// heuristic policies on seeds 0..199 of both variants
// (episode_stats_seeds_0_199.jsonl, 800 episodes recorded from Gymnasium on
// pybox2d 2.3.10). strider runs the same Box2D 2.3, so each episode's length,
// return (float64 bits, the rewards summed in step order), terminated,
// truncated and final hull x (float32 bits) are the reference's, not a draw
// of the same distribution.
#include <bit>
#include <string>

#include <gtest/gtest.h>

#include "env/episode.h"
#include "tests/support/golden.h"

namespace strider::env {
namespace {

struct Case {
  const char* env_id;
  bool hardcore;
  const char* policy;
  ScriptedPolicyKind kind;
};
constexpr Case kCases[] = {
    {"BipedalWalker-v3", false, "zero", ScriptedPolicyKind::kZero},
    {"BipedalWalker-v3", false, "heuristic", ScriptedPolicyKind::kHeuristic},
    {"BipedalWalkerHardcore-v3", true, "zero", ScriptedPolicyKind::kZero},
    {"BipedalWalkerHardcore-v3", true, "heuristic", ScriptedPolicyKind::kHeuristic},
};

TEST(EpisodeStats, EveryRecordedEpisodeIsTheReferencesBitForBit) {
  const auto lines =
      testing::ReadJsonLines(testing::ReferencePath("episode_stats_seeds_0_199.jsonl"));
  ASSERT_EQ(lines.size(), 800u) << "episode_stats_seeds_0_199.jsonl not found beside the clone?";
  int compared = 0, finished = 0;
  for (const Case& c : kCases) {
    ScriptedPolicy policy(c.kind);
    for (const auto& j : lines) {
      if (j["env_id"] != c.env_id || j["policy"] != c.policy) continue;
      const uint64_t seed = j["seed"].get<uint64_t>();
      SCOPED_TRACE(std::string(c.env_id) + " " + c.policy + " seed " + std::to_string(seed));
      BipedalWalker w({.hardcore = c.hardcore});
      const EpisodeResult e = RunEpisode(w, seed, policy);
      EXPECT_EQ(e.steps, j["steps"].get<int>());
      EXPECT_EQ(std::bit_cast<uint64_t>(e.ret), std::bit_cast<uint64_t>(j["ret"].get<double>()))
          << e.ret << " vs " << j["ret"].get<double>();
      EXPECT_EQ(e.terminated, j["terminated"].get<bool>());
      EXPECT_EQ(e.truncated, j["truncated"].get<bool>());
      EXPECT_EQ(std::bit_cast<uint32_t>(e.final_hull_x),
                std::bit_cast<uint32_t>(static_cast<float>(j["final_hull_x"].get<double>())));
      if (e.final_hull_x > kFinishX) ++finished;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 800);
  EXPECT_GT(finished, 0);  // the heuristic finishes some normal courses
}

}  // namespace
}  // namespace strider::env
