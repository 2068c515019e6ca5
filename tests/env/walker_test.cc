#include "env/walker.h"

#include <cmath>

#include <gtest/gtest.h>

#include "env/episode.h"
#include "tests/support/status_matchers.h"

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

namespace strider::env {
namespace {

// The reference clips |a| to 1 for the torque and keeps the sign for the
// speed, so 5 and 1 (and -7 and -1) give the same episode bit for bit.
TEST(Walker, OutOfRangeActionSaturatesLikeOne) {
  BipedalWalker a, b;
  a.Reset(3);
  b.Reset(3);
  for (int t = 0; t < 60; ++t) {
    const double s = (t / 10) % 2 == 0 ? 1.0 : -1.0;
    const auto ra = a.Step(Action{5.0 * s, -7.0 * s, 1.5, -3.0});
    const auto rb = b.Step(Action{1.0 * s, -1.0 * s, 1.0, -1.0});
    ASSERT_OK(ra);
    ASSERT_OK(rb);
    ASSERT_EQ(ra->obs, rb->obs) << t;
    ASSERT_EQ(ra->reward, rb->reward) << t;
    if (ra->terminated) break;
  }
}

TEST(Walker, RefusesInfiniteActionAndStaysUsable) {
  BipedalWalker w;
  w.Reset(0);
  const auto bad = w.Step(Action{0, 0, -INFINITY, 0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("action[2] is infinite"), std::string::npos);
  EXPECT_OK(w.Step(Action{0, 0, 0, 0}));
  EXPECT_EQ(w.elapsed_steps(), 1);
}

}  // namespace
}  // namespace strider::env
