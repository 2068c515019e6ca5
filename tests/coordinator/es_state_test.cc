// The coordinator's ES state without sockets: units fixed by the config,
// result validation, checkpoint round trip, warm start.
#include "coordinator/es_state.h"
#include "tests/support/es_config.h"
#include "tests/support/status_matchers.h"

#include <cmath>

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

config::EsConfig Small() {
  return testing::SmallEsConfig({.population = 10,
                                 .pairs_per_unit = 2,
                                 .generations = 10,
                                 .eval_every = 5,
                                 .eval_episodes = 3});
}

TEST(EsState, UnitsDependOnlyOnTheConfig) {
  EsState s(Small());
  const auto units = s.MakeUnits();  // generation 0 evaluates
  ASSERT_EQ(units.size(), 3u + 2u);  // 5 pairs in units of 2, then 3 episodes in units of 2
  EXPECT_EQ(units[2].items, (std::vector<uint32_t>{4}));
  EXPECT_EQ(units[3].kind, UnitKindTag::kEval);
  EXPECT_EQ(units[4].items, (std::vector<uint32_t>{2}));
}

wire::UnitResult GoodResult(const UnitSpec& u) {
  wire::UnitResult r;
  r.set_unit_id(u.id);
  const size_t per_item = u.kind == UnitKindTag::kTrain ? 2 : 1;  // a pair, or one episode
  for (size_t k = 0; k < per_item * u.items.size(); ++k) {
    auto* o = r.add_outcomes();
    o->set_ret(1.0);
    o->set_steps(10);
  }
  for (int k = 0; k < 24; ++k) {
    r.mutable_obs_stats()->add_sum(0.5);
    r.mutable_obs_stats()->add_sumsq(1.0);
  }
  r.mutable_obs_stats()->set_count(20);
  return r;
}

TEST(EsState, ValidationRefusesWrongCountsNaNAndImpossibleStatistics) {
  EsState s(Small());
  const UnitSpec u = s.MakeUnits()[0];
  EXPECT_OK(s.CheckResult(u, GoodResult(u)));
  auto r = GoodResult(u);
  r.mutable_outcomes()->RemoveLast();
  EXPECT_FALSE(s.CheckResult(u, r).ok());
  r = GoodResult(u);
  r.mutable_outcomes(1)->set_ret(NAN);
  EXPECT_FALSE(s.CheckResult(u, r).ok());
  r = GoodResult(u);
  r.mutable_outcomes(1)->set_steps(5000);  // beyond the time limit
  EXPECT_FALSE(s.CheckResult(u, r).ok());
  r = GoodResult(u);
  r.mutable_obs_stats()->set_count(1e9);  // more observations than steps
  EXPECT_FALSE(s.CheckResult(u, r).ok());
  r = GoodResult(u);
  r.mutable_obs_stats()->mutable_sum()->RemoveLast();
  EXPECT_FALSE(s.CheckResult(u, r).ok());
}

// Units' observation sums with values whose sum depends on the order of
// addition, so that a merge out of unit order would show in the bits.
wire::UnitResult SkewedResult(const UnitSpec& u) {
  wire::UnitResult r = GoodResult(u);
  for (int k = 0; k < 24; ++k) {
    const double x = 1.0 / (3.0 + static_cast<double>(u.id * 7 % 11)) + 0.01 * k;
    r.mutable_obs_stats()->set_sum(k, 20 * x);
    r.mutable_obs_stats()->set_sumsq(k, 20 * x * x);
  }
  return r;
}

TEST(EsState, ResultsInAnyOrderGiveTheSameBits) {
  config::EsConfig c = Small();
  c.population = 40;  // 10 train units
  c.eval_every = 0;
  std::string want;
  for (const std::vector<size_t>& order : {std::vector<size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9},
                                           std::vector<size_t>{9, 8, 7, 6, 5, 4, 3, 2, 1, 0},
                                           std::vector<size_t>{3, 0, 1, 7, 2, 9, 4, 8, 6, 5}}) {
    EsState s(c);
    for (int g = 0; g < 2; ++g) {
      const auto units = s.MakeUnits();
      const double before = s.obs_totals().count;
      for (size_t k = 0; k < order.size(); ++k) {
        const UnitSpec& u = units[order[k]];
        auto checked = s.CheckResult(u, SkewedResult(u));
        ASSERT_TRUE(checked.ok()) << checked.status().message();
        s.StoreResult(u, *checked);
        // Mid-generation the total a checkpoint would save is the last
        // generation's: nothing of this one merged into it yet.
        EXPECT_EQ(s.obs_totals().count, before);
      }
      s.Update();
    }
    EXPECT_GT(s.obs_totals().count, 0);
    wire::EsCheckpoint ckpt;
    s.SaveTo(&ckpt);
    if (want.empty()) {
      want = ckpt.SerializeAsString();
    } else {
      EXPECT_EQ(ckpt.SerializeAsString(), want);
    }
  }
}

// `state` through its first generation (a good result for every unit) and
// updated; its checkpoint then.
wire::EsCheckpoint OneGeneration(EsState* state) {
  for (const UnitSpec& u : state->MakeUnits()) {
    state->StoreResult(u, *state->CheckResult(u, GoodResult(u)));
  }
  state->Update();
  wire::EsCheckpoint c;
  state->SaveTo(&c);
  return c;
}

TEST(EsState, CheckpointRoundTripRestoresEveryBit) {
  EsState a(Small());
  const wire::EsCheckpoint c = OneGeneration(&a);
  EsState b(Small());
  ASSERT_OK(b.RestoreFrom(c));
  EXPECT_EQ(b.generation(), 1u);
  EXPECT_EQ(b.params(), a.params());
  wire::EsCheckpoint c2;
  b.SaveTo(&c2);
  EXPECT_EQ(c2.SerializeAsString(), c.SerializeAsString());
}

TEST(EsState, RestoreRefusesBadCheckpointsAndKeepsItsState) {
  EsState a(Small());
  wire::EsCheckpoint c;
  a.SaveTo(&c);
  EsState b(Small());
  const auto before = b.params();
  auto bad = c;
  bad.mutable_params()->RemoveLast();
  EXPECT_FALSE(b.RestoreFrom(bad).ok());
  bad = c;
  bad.set_params(0, INFINITY);
  EXPECT_FALSE(b.RestoreFrom(bad).ok());
  bad = c;
  bad.set_adam_v(0, -1.0);
  EXPECT_FALSE(b.RestoreFrom(bad).ok());
  EXPECT_EQ(b.params(), before);
  EXPECT_EQ(b.generation(), 0u);
}

TEST(EsState, WarmStartTakesParametersButStartsAtGenerationZero) {
  EsState a(Small());
  const wire::EsCheckpoint c = OneGeneration(&a);
  config::EsConfig other = Small();
  other.seed = 99;
  EsState b(other);
  ASSERT_OK(b.WarmStartFrom(c));
  EXPECT_EQ(b.params(), a.params());
  EXPECT_EQ(b.generation(), 0u);
  config::EsConfig wider = Small();
  wider.hidden = {8};
  EsState w(wider);
  EXPECT_FALSE(w.WarmStartFrom(c).ok());
}

}  // namespace
}  // namespace strider::coordinator
