// Robust fitness (episodes_per_candidate = k): every perturbation scored on k
// terrains, both members of a pair on the same ones. Its seeds, its units, the
// ranks over the means, the worker's episodes, the key on the wire and in the
// file (the real `strider` over real processes and sockets:
// tests/process/robust_fitness_process_test.cc).
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "common/es_seeds.h"
#include "coordinator/es_state.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "tests/support/es_config.h"
#include "tests/support/status_matchers.h"
#include "tests/support/wire_round_trip.h"
#include "worker/unit_evaluator.h"

namespace strider {
namespace {

TEST(RobustFitness, TerrainZeroIsTheOneTerrainSeedAndTheOthersDiffer) {
  std::set<uint64_t> seen;
  for (uint64_t pair = 0; pair < 50; ++pair) {
    EXPECT_EQ(common::TrainEnvSeed(9, 3, pair, 0), common::TrainEnvSeed(9, 3, pair));
    for (uint64_t t = 0; t < 16; ++t) {
      const uint64_t s = common::TrainEnvSeed(9, 3, pair, t);
      EXPECT_EQ(common::SeedSetOf(s), common::SeedSet::kTraining);
      seen.insert(s);
    }
  }
  EXPECT_EQ(seen.size(), 50u * 16);  // no terrain twice
}

config::EsConfig Small(int k) {
  return testing::SmallEsConfig(
      {.population = 10, .episodes_per_candidate = k, .pairs_per_unit = 2, .eval_every = 0});
}

TEST(RobustFitness, UnitsHoldEveryPairOnEveryTerrain) {
  const coordinator::EsState s(Small(3));
  EXPECT_EQ(s.num_episode_pairs(), 15);
  const auto units = s.MakeUnits();
  ASSERT_EQ(units.size(), 8u);  // 15 episode pairs in units of 2
  std::vector<uint32_t> items;
  for (const auto& u : units) items.insert(items.end(), u.items.begin(), u.items.end());
  std::vector<uint32_t> want(15);
  for (uint32_t q = 0; q < 15; ++q) want[q] = q;
  EXPECT_EQ(items, want);
}

// A unit's result whose episode pair q has returns plus(q), minus(q).
template <typename Plus, typename Minus>
wire::UnitResult Result(const coordinator::UnitSpec& u, Plus plus, Minus minus) {
  wire::UnitResult r;
  r.set_unit_id(u.id);
  for (uint32_t q : u.items) {
    for (double ret : {plus(q), minus(q)}) {
      auto* o = r.add_outcomes();
      o->set_ret(ret);
      o->set_steps(10);
    }
  }
  for (int k = 0; k < 24; ++k) {
    r.mutable_obs_stats()->add_sum(0);
    r.mutable_obs_stats()->add_sumsq(0);
  }
  return r;
}

// One generation of `s` with the given returns; the parameters after it.
template <typename Plus, typename Minus>
std::vector<float> Step(coordinator::EsState& s, Plus plus, Minus minus) {
  for (const auto& u : s.MakeUnits()) {
    auto checked = s.CheckResult(u, Result(u, plus, minus));
    EXPECT_TRUE(checked.ok()) << checked.status().message();
    if (checked.ok()) s.StoreResult(u, *checked);
  }
  s.Update();
  return s.params();
}

// Pair p's returns: whole numbers, so that means are exact. With two terrains
// at fit - d and fit + d, the first terrain alone ranks the pairs otherwise
// (d grows with p), so only ranks over the means give k = 1's update.
double Fit(uint32_t p, int sign) { return sign * (7.0 * ((p * 3) % 5)) + p; }
double Spread(uint32_t p) { return 10.0 * p; }

TEST(RobustFitness, RanksAreOverEachCandidatesMeanReturn) {
  coordinator::EsState one(Small(1)), two(Small(2));
  const auto want = Step(
      one, [](uint32_t p) { return Fit(p, +1); }, [](uint32_t p) { return Fit(p, -1); });
  auto terrain = [](uint32_t q) { return q % 2 == 0 ? -1.0 : 1.0; };
  const auto got = Step(
      two, [&](uint32_t q) { return Fit(q / 2, +1) + terrain(q) * Spread(q / 2); },
      [&](uint32_t q) { return Fit(q / 2, -1) - terrain(q) * Spread(q / 2); });
  EXPECT_EQ(got, want);

  coordinator::EsState first_only(Small(1));
  const auto first = Step(
      first_only, [](uint32_t p) { return Fit(p, +1) - Spread(p); },
      [](uint32_t p) { return Fit(p, -1) + Spread(p); });
  EXPECT_NE(first, want) << "the test's returns do not tell a mean from the first terrain";
}

// The worker's episodes: episode pair q is pair q / k on terrain q % k, so with
// k = 2 episode pairs 0 and 2 are k = 1's pairs 0 and 1 (terrain 0), and
// episode pair 1 is pair 0's noise on another terrain.
TEST(RobustFitness, TheWorkerRunsEachPairsNoiseOnEachOfItsTerrains) {
  auto evaluate = [](int k, std::vector<uint32_t> items) {
    config::EsConfig c = Small(k);
    c.max_episode_steps = 150;
    c.adaptive_episode_cap = false;
    const coordinator::EsState state(c);
    wire::GenerationData data;
    state.FillGenerationData(&data);
    worker::UnitEvaluator evaluator(c);
    wire::WorkUnit unit;
    unit.set_kind(wire::TRAIN);
    unit.mutable_items()->Assign(items.begin(), items.end());
    std::vector<std::pair<double, uint32_t>> out;
    const wire::UnitResult result = evaluator.Evaluate(unit, worker::SnapshotFromWire(data));
    for (const auto& o : result.outcomes()) {
      out.emplace_back(o.ret(), o.steps());
    }
    return out;
  };
  const auto one = evaluate(1, {0, 1});
  const auto two = evaluate(2, {0, 1, 2});
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), 6u);
  EXPECT_EQ(two[0], one[0]);
  EXPECT_EQ(two[1], one[1]);
  EXPECT_EQ(two[4], one[2]);
  EXPECT_EQ(two[5], one[3]);
  EXPECT_NE(two[2], two[0]) << "terrain 1 of pair 0 ran terrain 0";
}

TEST(RobustFitness, TheKeyIsValidatedAndKeptByTheWireAndTheFile) {
  config::EsConfig c;
  for (int bad : {0, -1, 1025}) {
    c.episodes_per_candidate = bad;
    const Status s = config::ValidateEsConfig(c);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("episodes_per_candidate must be in [1, 1024]"), std::string::npos);
  }
  c.episodes_per_candidate = 16;
  ASSERT_OK(config::ValidateEsConfig(c));
  auto back = testing::ThroughTheWire(c);
  ASSERT_OK(back);
  EXPECT_EQ(back->episodes_per_candidate, 16);
  auto parsed =
      run::ParseConfig<config::EsConfig>(run::ConfigToToml(c), "k.toml", config::EsConfig{});
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->episodes_per_candidate, 16);
  // A config of before the key, on the wire and in a file, is one terrain.
  wire::EsConfigMsg old;
  proto::ToWire(config::EsConfig{}, &old);
  EXPECT_EQ(old.episodes_per_candidate(), 0u);  // not written
  EXPECT_EQ(proto::FromWire(old)->episodes_per_candidate, 1);
  EXPECT_EQ(run::ConfigToToml(config::EsConfig{}).find("episodes_per_candidate"),
            std::string::npos);
}

}  // namespace
}  // namespace strider
