// EsConfig::stall_steps: a training episode whose walker stops advancing ends
// early with what it had earned (the first steps of the full episode, to the
// bit); a walker that walks is never cut; the key is validated and survives
// the wire and the TOML file.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/es_seeds.h"
#include "config/es_config.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "tests/support/status_matchers.h"
#include "tests/support/wire_round_trip.h"
#include "worker/episode_runner.h"

namespace strider::worker {
namespace {

const std::string kCommitted = std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb";

// A policy from the hardcore ES run (docs/hardcore.md) that stands before a
// stump until the time limit on this validation seed.
const std::string kStander =
    std::string(STRIDER_SOURCE_DIR) + "/docs/results/runs/es_hardcore/checkpoints/best.pb";

struct Loaded {
  config::EsConfig config;
  std::vector<float> params;
  PolicySnapshot snap;
};

Loaded Load(const std::string& path) {
  Loaded l;
  auto ckpt = run::LoadCheckpoint(path);
  EXPECT_TRUE(ckpt.ok()) << ckpt.status().message();
  if (!ckpt.ok()) return l;
  auto config = proto::FromWire(ckpt->config());
  EXPECT_OK(config);
  if (config.ok()) l.config = *config;
  l.snap.normalizer.Update(*proto::FromWire(ckpt->obs_totals(), common::kPolicyObsSize));
  l.params.assign(ckpt->params().begin(), ckpt->params().end());
  return l;
}

TEST(Stall, AStandingWalkerIsCutWithTheReturnItHadEarned) {
  const Loaded l = Load(kStander);
  ASSERT_FALSE(l.params.empty());
  EpisodeRunner runner(l.config);
  const uint64_t seed = common::ValidationEnvSeed(0);
  const float* p = l.params.data();
  const EpisodeOutcome full = runner.Run(p, l.snap, seed, 0, true, nullptr, 0);
  ASSERT_FALSE(full.stalled);
  ASSERT_EQ(full.end, env::EpisodeEnd::kTimedOut);
  ASSERT_EQ(full.steps, 2000) << "the walker should stand until the time limit";

  const EpisodeOutcome cut = runner.Run(p, l.snap, seed, 0, true, nullptr, 100);
  EXPECT_TRUE(cut.stalled);
  EXPECT_EQ(cut.end, env::EpisodeEnd::kTimedOut);
  EXPECT_GE(cut.steps, 100);
  EXPECT_LT(cut.steps, 1500);
  EXPECT_EQ(cut.obstacle, env::CourseFeature::kStump);
  // It had not got 1 m further in its last 100 steps.
  EXPECT_LT(std::abs(cut.final_hull_x - full.final_hull_x), 1.0f);

  // Its return is that of the full episode's first cut.steps steps, to the bit.
  const EpisodeOutcome first = runner.Run(p, l.snap, seed, cut.steps, true, nullptr, 0);
  EXPECT_FALSE(first.stalled);
  EXPECT_EQ(first.steps, cut.steps);
  EXPECT_EQ(first.ret, cut.ret);

  // With a stall penalty, that return less the penalty; a walker that is not
  // cut pays nothing.
  const EpisodeOutcome fined = runner.Run(p, l.snap, seed, 0, true, nullptr, 100, 100.0);
  EXPECT_TRUE(fined.stalled);
  EXPECT_EQ(fined.steps, cut.steps);
  EXPECT_EQ(fined.ret, cut.ret - 100.0);
  const EpisodeOutcome unfined = runner.Run(p, l.snap, seed, 0, true, nullptr, 0, 100.0);
  EXPECT_EQ(unfined.ret, full.ret);
}

TEST(Stall, AWalkingWalkerIsNeverCut) {
  const Loaded l = Load(kCommitted);
  ASSERT_FALSE(l.params.empty());
  EpisodeRunner runner(l.config);
  for (uint64_t j = 0; j < 3; ++j) {
    const uint64_t seed = common::ValidationEnvSeed(j);
    const float* p = l.params.data();
    const EpisodeOutcome free = runner.Run(p, l.snap, seed, 0, true, nullptr, 0);
    const EpisodeOutcome watched = runner.Run(p, l.snap, seed, 0, true, nullptr, 50);
    EXPECT_FALSE(watched.stalled) << "seed " << seed;
    EXPECT_EQ(watched.steps, free.steps);
    EXPECT_EQ(watched.ret, free.ret);
    EXPECT_EQ(watched.end, env::EpisodeEnd::kFinished);
  }
}

TEST(Stall, TheKeyIsValidatedAndKeptByTheWireAndTheFile) {
  config::EsConfig c;
  c.stall_steps = 5;
  const Status s = config::ValidateEsConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("stall_steps must be 0 (never) or in [10, 100000]"),
            std::string::npos);
  c.stall_steps = 0;
  c.stall_penalty = 100;
  const Status orphan = config::ValidateEsConfig(c);
  ASSERT_FALSE(orphan.ok());
  EXPECT_NE(orphan.message().find("stall_penalty needs stall_steps > 0"), std::string::npos);
  c.stall_steps = 250;
  c.stall_penalty = -1;
  EXPECT_FALSE(config::ValidateEsConfig(c).ok());
  c.stall_penalty = 100;
  ASSERT_OK(config::ValidateEsConfig(c));

  auto back = testing::ThroughTheWire(c);
  ASSERT_OK(back);
  EXPECT_EQ(back->stall_steps, 250);
  EXPECT_EQ(back->stall_penalty, 100);

  auto parsed =
      run::ParseConfig<config::EsConfig>(run::ConfigToToml(c), "stall.toml", config::EsConfig{});
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->stall_steps, 250);
  EXPECT_EQ(parsed->stall_penalty, 100);
  auto none = run::ParseConfig<config::EsConfig>(run::ConfigToToml(config::EsConfig{}), "none.toml",
                                                 config::EsConfig{});
  ASSERT_OK(none);
  EXPECT_EQ(none->stall_steps, 0);
  EXPECT_EQ(run::ConfigToToml(config::EsConfig{}).find("stall_steps"), std::string::npos);
}

}  // namespace
}  // namespace strider::worker
