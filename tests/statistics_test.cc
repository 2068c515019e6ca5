// Episode statistics of the scripted policies on seeds 0..199 of both
// variants, against the reference's outcomes (episode_stats_seeds_0_199.jsonl).
//
// Box2D 2.4.1 solves joints and contacts differently from the reference's 2.3,
// so single trajectories diverge chaotically and each seed's outcome is in
// effect a fresh draw; the comparison is therefore statistical. For the
// heuristic, means and outcome shares must agree within 3 standard errors
// (Welch / two-proportion z; about 1 in 370 for a true match, and since the
// episodes are deterministic the verdict never flickers). The zero policy is
// nearly deterministic (std about 0.1), so its bounds are tight absolutes: the
// fall takes 118 steps on average in both, and the return differs only by the
// posture in which 2.4.1's solver lets the hull touch down (docs/parity.md).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "env/episode.h"
#include "tests/golden.h"

namespace strider::env {
namespace {

struct Outcomes {
  std::vector<double> ret, steps;
  int finished = 0, truncated = 0, fell = 0;  // passed the finish line / time limit / other end
  void Add(double r, int n, bool trunc, double final_x) {
    ret.push_back(r);
    steps.push_back(n);
    if (final_x > kFinishX)
      ++finished;
    else if (trunc)
      ++truncated;
    else
      ++fell;
  }
};

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double Var(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}
double WelchZ(const std::vector<double>& a, const std::vector<double>& b) {
  const double se =
      std::sqrt(Var(a) / static_cast<double>(a.size()) + Var(b) / static_cast<double>(b.size()));
  return se == 0 ? 0 : (Mean(a) - Mean(b)) / se;
}
double ProportionZ(int ka, int kb, int n) {
  const double p = (ka + kb) / (2.0 * n);
  const double se = std::sqrt(p * (1 - p) * 2.0 / n);
  return se == 0 ? 0 : (ka - kb) / (n * se);
}

Outcomes Reference(const std::string& env_id, const std::string& policy) {
  Outcomes o;
  for (const auto& j :
       testing::ReadJsonLines(testing::ReferencePath("episode_stats_seeds_0_199.jsonl"))) {
    if (j["env_id"] != env_id || j["policy"] != policy) continue;
    o.Add(j["ret"].get<double>(), j["steps"].get<int>(), j["truncated"].get<bool>(),
          j["final_hull_x"].get<double>());
  }
  return o;
}

Outcomes Ours(bool hardcore, ScriptedPolicyKind kind) {
  Outcomes o;
  ScriptedPolicy policy(kind);
  for (uint64_t seed = 0; seed < 200; ++seed) {
    BipedalWalker w({.hardcore = hardcore});
    const EpisodeResult e = RunEpisode(w, seed, policy);
    o.Add(e.ret, e.steps, e.truncated, e.final_hull_x);
  }
  return o;
}

struct Variant {
  bool hardcore;
  const char* env_id;
};
constexpr Variant kVariants[] = {{false, "BipedalWalker-v3"}, {true, "BipedalWalkerHardcore-v3"}};

TEST(Statistics, ZeroPolicyFallsLikeTheReference) {
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.env_id);
    const Outcomes ref = Reference(v.env_id, "zero");
    ASSERT_EQ(ref.ret.size(), 200u) << "episode_stats_seeds_0_199.jsonl not found beside the clone";
    const Outcomes ours = Ours(v.hardcore, ScriptedPolicyKind::kZero);
    EXPECT_EQ(ours.fell, 200);
    EXPECT_EQ(ref.fell, 200);
    EXPECT_NEAR(Mean(ours.steps), Mean(ref.steps), 2.0);
    EXPECT_NEAR(Mean(ours.ret), Mean(ref.ret), 0.3);
    for (double r : ours.ret) EXPECT_NEAR(r, -92, 1.0);
  }
}

TEST(Statistics, HeuristicPolicyMatchesTheReferenceWithinThreeStandardErrors) {
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.env_id);
    const Outcomes ref = Reference(v.env_id, "heuristic");
    ASSERT_EQ(ref.ret.size(), 200u);
    const Outcomes ours = Ours(v.hardcore, ScriptedPolicyKind::kHeuristic);
    EXPECT_LT(std::abs(WelchZ(ours.ret, ref.ret)), 3.0)
        << "mean return " << Mean(ours.ret) << " vs " << Mean(ref.ret);
    EXPECT_LT(std::abs(WelchZ(ours.steps, ref.steps)), 3.0)
        << "mean length " << Mean(ours.steps) << " vs " << Mean(ref.steps);
    EXPECT_LT(std::abs(ProportionZ(ours.finished, ref.finished, 200)), 3.0)
        << "finished " << ours.finished << " vs " << ref.finished;
    EXPECT_LT(std::abs(ProportionZ(ours.truncated, ref.truncated, 200)), 3.0)
        << "truncated " << ours.truncated << " vs " << ref.truncated;
    EXPECT_LT(std::abs(ProportionZ(ours.fell, ref.fell, 200)), 3.0)
        << "fell " << ours.fell << " vs " << ref.fell;
  }
}

}  // namespace
}  // namespace strider::env
