// Verified results' rules, without sockets: which units are computed twice,
// how two results vote, and that a difference of one bit anywhere is one.
#include "coordinator/verified_units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace strider::coordinator {
namespace {

wire::UnitResult Result(uint64_t unit) {
  wire::UnitResult r;
  r.set_generation(3);
  r.set_unit_id(unit);
  for (int k = 0; k < 4; ++k) {
    auto* o = r.add_outcomes();
    o->set_ret(1.5 * k - 2);
    o->set_steps(100 + static_cast<uint32_t>(k));
  }
  for (int k = 0; k < 24; ++k) {
    r.mutable_obs_stats()->add_sum(0.25 * k);
    r.mutable_obs_stats()->add_sumsq(1.0 + k);
  }
  r.mutable_obs_stats()->set_count(406);
  return r;
}

TEST(VerifiedUnits, TheShareSaysHowManyUnitsAreComputedTwice) {
  VerifiedUnits v;
  EXPECT_TRUE(v.StartGeneration(100, 0).empty());
  EXPECT_EQ(v.StartGeneration(100, 1).size(), 100u);
  const size_t n = v.StartGeneration(20000, 0.25).size();
  EXPECT_GT(n, 4600u);
  EXPECT_LT(n, 5400u);
  // Not the same units each generation: a worker cannot learn which are checked.
  const auto a = v.StartGeneration(64, 0.5), b = v.StartGeneration(64, 0.5);
  EXPECT_NE(a, b);
}

TEST(VerifiedUnits, TwoWorkersThatAgreeCompleteAUnitAndOneThatDiffersIsCaught) {
  VerifiedUnits v;
  v.StartGeneration(3, 1);
  EXPECT_EQ(v.Add(0, "a", Result(0)), VerifiedUnits::Vote::kFirst);
  EXPECT_EQ(v.Add(0, "a", Result(0)), VerifiedUnits::Vote::kSameWorker);
  EXPECT_EQ(v.Add(0, "b", Result(0)), VerifiedUnits::Vote::kAgree);
  wire::UnitResult lie = Result(1);
  lie.mutable_outcomes(2)->set_ret(1000);
  EXPECT_EQ(v.Add(1, "liar", lie), VerifiedUnits::Vote::kFirst);
  EXPECT_EQ(*v.first_worker(1), "liar");
  EXPECT_EQ(v.Add(1, "b", Result(1)), VerifiedUnits::Vote::kDisagree);
  v.Settle(1);
  EXPECT_EQ(v.Add(1, "c", Result(1)), VerifiedUnits::Vote::kSettled);
}

TEST(VerifiedUnits, ALiarsFirstResultsAreForgotten) {
  VerifiedUnits v;
  v.StartGeneration(3, 1);
  v.Add(0, "liar", Result(0));
  v.Add(2, "a", Result(2));
  EXPECT_EQ(v.Waiting(), (std::vector<uint64_t>{0, 2}));
  v.Forget("liar");
  EXPECT_EQ(v.Waiting(), std::vector<uint64_t>{2});
  EXPECT_EQ(v.Add(0, "b", Result(0)), VerifiedUnits::Vote::kFirst);
}

TEST(VerifiedUnits, OneBitAnywhereMakesAnotherResult) {
  const wire::UnitResult r = Result(0);
  EXPECT_TRUE(SameResult(r, r));
  auto ulp = [](double x) { return std::nextafter(x, 1e300); };
  std::vector<wire::UnitResult> changed(6, r);
  changed[0].mutable_outcomes(3)->set_ret(ulp(r.outcomes(3).ret()));
  changed[1].mutable_outcomes(0)->set_steps(r.outcomes(0).steps() + 1);
  changed[2].mutable_obs_stats()->set_sum(23, ulp(r.obs_stats().sum(23)));
  changed[3].mutable_obs_stats()->set_sumsq(0, ulp(r.obs_stats().sumsq(0)));
  changed[4].mutable_obs_stats()->set_count(ulp(r.obs_stats().count()));
  changed[5].mutable_outcomes()->RemoveLast();
  for (const auto& c : changed) EXPECT_FALSE(SameResult(r, c)) << c.DebugString();
}

}  // namespace
}  // namespace strider::coordinator
