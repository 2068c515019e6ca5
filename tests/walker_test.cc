#include "env/walker.h"

#include <cmath>

#include <gtest/gtest.h>

#include "env/episode.h"

namespace strider::env {
namespace {

TEST(Walker, ZeroActionEpisodeFallsAfterAboutAHundredTwentySteps) {
  BipedalWalker w;
  ScriptedPolicy zero(ScriptedPolicyKind::kZero);
  const EpisodeResult e = RunEpisode(w, 0, zero);
  EXPECT_TRUE(e.terminated);
  EXPECT_GE(e.steps, 100);
  EXPECT_LE(e.steps, 140);
  EXPECT_NEAR(e.ret, -92, 5);
}

TEST(Walker, RefusesNaNAction) {
  BipedalWalker w;
  w.Reset(0);
  const auto r = w.Step(Action{0, NAN, 0, 0});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("action[1] is NaN"), std::string::npos);
  EXPECT_EQ(w.elapsed_steps(), 0);
}

}  // namespace
}  // namespace strider::env
