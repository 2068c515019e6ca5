// The terrain curriculum (config/curriculum.h): the ramp, the config on the
// wire (unset = no curriculum, the bytes of runs made before it), the ES
// worker's training units on the curriculum's terrain and its validation
// units on the true task, the A3C learner's episodes on its own steps'
// terrain and the A3C server's evaluation on the true task.
#include "config/curriculum.h"

#include <cmath>

#include <gtest/gtest.h>

#include "app/a3c_evaluator.h"
#include "common/mlp.h"
#include "common/policy_spec.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "tests/support/wire_round_trip.h"
#include "worker/a3c_learner.h"
#include "worker/unit_evaluator.h"

namespace strider::common {
namespace {

TEST(Curriculum, RampsLinearlyFromTheStartToOne) {
  EXPECT_EQ(config::CurriculumDifficulty(0.2, 10, 0), 0.2);
  EXPECT_DOUBLE_EQ(config::CurriculumDifficulty(0.2, 10, 5), 0.6);
  EXPECT_EQ(config::CurriculumDifficulty(0.2, 10, 10), 1.0);
  EXPECT_EQ(config::CurriculumDifficulty(0.2, 10, 1000), 1.0);
  EXPECT_EQ(config::CurriculumDifficulty(0.2, 0, 0), 1.0);  // no ramp: the true task
  EXPECT_EQ(config::CurriculumDifficulty(1.0, 10, 3), 1.0);
}

TEST(Curriculum, DefaultConfigsTrainOnTheTrueTask) {
  EXPECT_TRUE(config::EsTrainingTerrain(config::EsConfig{}, 0).reference());
  EXPECT_TRUE(config::A3cTrainingTerrain(config::A3cConfig{}, 0).reference());
  config::EsConfig c;
  c.hardcore = true;
  c.curriculum_start = 0.0;
  c.curriculum_generations = 4;
  c.obstacles = env::kPitBit;
  EXPECT_EQ(config::EsTrainingTerrain(c, 1),
            (env::TerrainOptions{.difficulty = 0.25, .obstacles = env::kPitBit}));
  EXPECT_EQ(config::EsTrainingTerrain(c, 4).difficulty, 1.0);
}

TEST(CurriculumWire, NoCurriculumLeavesTheNewFieldsUnset) {
  wire::EsConfigMsg es;
  proto::ToWire(config::EsConfig{}, &es);
  EXPECT_FALSE(es.has_curriculum_start());
  EXPECT_EQ(es.curriculum_generations(), 0u);
  EXPECT_EQ(es.obstacles(), 0u);
  wire::A3cConfigMsg a3c;
  proto::ToWire(config::A3cConfig{}, &a3c);
  EXPECT_FALSE(a3c.has_curriculum_start());
  EXPECT_EQ(a3c.curriculum_steps(), 0u);
  EXPECT_EQ(a3c.obstacles(), 0u);
  // A message from before the fields existed reads as no curriculum.
  wire::EsConfigMsg old = es;
  old.clear_curriculum_start();
  const auto back = proto::FromWire(old);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->curriculum_start, 1.0);
  EXPECT_EQ(back->obstacles, env::kAllObstacles);
}

TEST(CurriculumWire, RoundTripsAndRefusesBadValues) {
  config::EsConfig c;
  c.hardcore = true;
  c.curriculum_start = 0.0;  // set on the wire although it is proto3's default
  c.curriculum_generations = 9;
  c.obstacles = env::kStumpBit | env::kStairsBit;
  wire::EsConfigMsg m;
  const auto back = testing::ThroughTheWire(c, &m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(proto::SameConfig(*back, c));
  EXPECT_EQ(back->curriculum_start, 0.0);
  EXPECT_EQ(back->obstacles, c.obstacles);
  wire::EsConfigMsg bad = m;
  bad.set_obstacles(8);
  EXPECT_FALSE(proto::FromWire(bad).ok());
  bad = m;
  bad.set_curriculum_start(std::nan(""));
  EXPECT_FALSE(proto::FromWire(bad).ok());

  config::A3cConfig a;
  a.hardcore = true;
  a.curriculum_start = 0.5;
  a.curriculum_steps = 123456789;
  a.obstacles = env::kPitBit;
  wire::A3cConfigMsg am;
  proto::ToWire(a, &am);
  const auto aback = proto::FromWire(am);
  ASSERT_TRUE(aback.ok()) << aback.status().message();
  EXPECT_TRUE(proto::SameConfig(*aback, a));
  am.set_curriculum_start(-1);
  EXPECT_FALSE(proto::FromWire(am).ok());
}

config::EsConfig SmallHardcore() {
  config::EsConfig c;
  c.hardcore = true;
  c.hidden = {8};
  c.max_episode_steps = 300;
  return c;
}

// One unit of `kind` (items 0 and 1) of generation `generation`, evaluated
// with `config` on initial parameters.
wire::UnitResult EvaluateUnit(const config::EsConfig& config, wire::UnitKind kind,
                              uint64_t generation) {
  worker::PolicySnapshot snap;
  snap.generation = generation;
  snap.params = Mlp(PolicyShape(config)).InitParams(3);
  wire::WorkUnit unit;
  unit.set_generation(generation);
  unit.set_kind(kind);
  unit.add_items(0);
  unit.add_items(1);
  worker::UnitEvaluator evaluator(config);
  return evaluator.Evaluate(unit, snap);
}

TEST(CurriculumEs, TrainingUnitsRunTheCurriculumAndValidationTheTrueTask) {
  config::EsConfig curriculum = SmallHardcore();
  curriculum.curriculum_start = 0.0;  // generation 0: no obstacles at all
  curriculum.curriculum_generations = 10;
  const config::EsConfig plain = SmallHardcore();
  const auto train_c = EvaluateUnit(curriculum, wire::TRAIN, 0);
  const auto train_p = EvaluateUnit(plain, wire::TRAIN, 0);
  EXPECT_NE(train_c.SerializeAsString(), train_p.SerializeAsString());
  // From generation 10 on the ramp is over: the true task again.
  EXPECT_EQ(EvaluateUnit(curriculum, wire::TRAIN, 10).SerializeAsString(),
            EvaluateUnit(plain, wire::TRAIN, 10).SerializeAsString());
  // Validation always runs the unmodified terrain, also after training units.
  EXPECT_EQ(EvaluateUnit(curriculum, wire::EVAL, 0).SerializeAsString(),
            EvaluateUnit(plain, wire::EVAL, 0).SerializeAsString());
  worker::UnitEvaluator evaluator(curriculum);
  worker::PolicySnapshot snap;
  snap.params = Mlp(PolicyShape(curriculum)).InitParams(3);
  wire::WorkUnit train, eval;
  train.set_kind(wire::TRAIN);
  train.add_items(0);
  eval.set_kind(wire::EVAL);
  eval.add_items(0);
  eval.add_items(1);
  evaluator.Evaluate(train, snap);
  EXPECT_EQ(evaluator.Evaluate(eval, snap).SerializeAsString(),
            EvaluateUnit(plain, wire::EVAL, 0).SerializeAsString());
}

config::EsConfig StumpMix(double share) {
  config::EsConfig c = SmallHardcore();
  c.curriculum_generations = 10;
  c.mix_share = share;
  c.mix_obstacles = env::kStumpBit;
  c.mix_curriculum_start = 0.5;
  return c;
}

// A train unit of generation 2 with pairs 0 .. pairs - 1, evaluated with
// `config` on the initial parameters of `init_seed`.
wire::UnitResult EvaluatePairs(const config::EsConfig& config, uint32_t pairs, uint64_t init_seed) {
  worker::PolicySnapshot snap;
  snap.generation = 2;
  snap.params = Mlp(PolicyShape(config)).InitParams(init_seed);
  wire::WorkUnit unit;
  unit.set_generation(2);
  unit.set_kind(wire::TRAIN);
  for (uint32_t p = 0; p < pairs; ++p) unit.add_items(p);
  worker::UnitEvaluator evaluator(config);
  return evaluator.Evaluate(unit, snap);
}

TEST(CurriculumMix, PicksItsShareOfPairsByAHashOfTheirSeed) {
  for (double share : {0.0, 0.3, 1.0}) {
    const config::EsConfig c = StumpMix(share);
    int mixed = 0;
    for (uint64_t g = 0; g < 20; ++g)
      for (uint64_t p = 0; p < 1000; ++p) mixed += config::EsMixPair(c, g, p) ? 1 : 0;
    EXPECT_NEAR(mixed / 20000.0, share, 0.01) << share;
  }
  const config::EsConfig c = StumpMix(0.5);
  int differs = 0;
  for (uint64_t p = 0; p < 64; ++p) {
    const bool mixed = config::EsMixPair(c, 3, p);
    EXPECT_EQ(mixed, config::EsMixPair(c, 3, p));  // a pure function
    differs += mixed != config::EsMixPair(c, 4, p) ? 1 : 0;
    const env::TerrainOptions t = config::EsTrainingTerrain(c, 5, p);
    if (mixed) {
      EXPECT_EQ(config::EsTrainingTerrain(c, 3, p).obstacles, env::kStumpBit);
      EXPECT_DOUBLE_EQ(config::EsTrainingTerrain(c, 3, p).difficulty, 0.65);  // 0.5 + 0.5 * 3 / 10
    } else {
      EXPECT_EQ(config::EsTrainingTerrain(c, 3, p), config::EsTrainingTerrain(c, 3));
    }
    EXPECT_TRUE(t.obstacles == env::kStumpBit || t.reference());
  }
  EXPECT_GT(differs, 10);  // another generation, other pairs
  config::EsConfig other = c;
  other.seed = 2;
  int same = 0;
  for (uint64_t p = 0; p < 64; ++p)
    same += config::EsMixPair(c, 3, p) == config::EsMixPair(other, 3, p) ? 1 : 0;
  EXPECT_LT(same, 56);  // another run seed, other pairs
}

TEST(CurriculumMix, EachPairRunsItsOwnCourse) {
  // Every pair on the mix course equals the main course restricted to stumps
  // with the mix course's ramp; the half-mixed unit's pairs each equal one of
  // the two, as EsMixPair says.
  config::EsConfig stumps = SmallHardcore();
  stumps.curriculum_generations = 10;
  stumps.curriculum_start = 0.5;
  stumps.obstacles = env::kStumpBit;
  const config::EsConfig all_mixed = StumpMix(1.0), half = StumpMix(0.5), none = SmallHardcore();
  auto evaluate = [](const config::EsConfig& config) { return EvaluatePairs(config, 12, 3); };
  const auto rs = evaluate(stumps), rm = evaluate(all_mixed), rh = evaluate(half),
             rn = evaluate(none);
  ASSERT_EQ(rh.outcomes_size(), 24);
  int mixed = 0;
  for (int k = 0; k < 24; ++k) {
    EXPECT_EQ(rm.outcomes(k).SerializeAsString(), rs.outcomes(k).SerializeAsString()) << k;
    const bool m = config::EsMixPair(half, 2, static_cast<uint64_t>(k / 2));
    mixed += m && k % 2 == 0 ? 1 : 0;
    EXPECT_EQ(rh.outcomes(k).SerializeAsString(), (m ? rs : rn).outcomes(k).SerializeAsString())
        << k;
  }
  EXPECT_GT(mixed, 0);
  EXPECT_LT(mixed, 12);
  EXPECT_NE(rs.SerializeAsString(), rn.SerializeAsString());
}

// mix_fall_penalty = false with fall_penalty = true: a fall costs nothing on
// the mix course's pairs and the true -100 on the main course's. Each
// mix-course episode's return is the true one plus 100 if it fell; every
// main-course episode is unchanged.
TEST(CurriculumMix, ItsFallPenaltyAppliesToItsPairsOnly) {
  config::EsConfig truth = StumpMix(0.5);
  truth.fall_penalty = true;
  config::EsConfig shaped = truth;
  shaped.mix_fall_penalty = false;
  auto evaluate = [](const config::EsConfig& config) { return EvaluatePairs(config, 16, 5); };
  const auto rt = evaluate(truth), rs = evaluate(shaped);
  ASSERT_EQ(rt.outcomes_size(), 32);
  int mix_falls = 0, main_episodes = 0;
  for (int k = 0; k < 32; ++k) {
    const double diff = rs.outcomes(k).ret() - rt.outcomes(k).ret();
    EXPECT_EQ(rs.outcomes(k).steps(), rt.outcomes(k).steps()) << k;
    if (config::EsMixPair(truth, 2, static_cast<uint64_t>(k / 2))) {
      EXPECT_TRUE(diff == 0 || std::abs(diff - 100) < 1e-9) << k << ": " << diff;
      mix_falls += diff > 50 ? 1 : 0;
    } else {
      EXPECT_EQ(diff, 0) << k;
      ++main_episodes;
    }
  }
  EXPECT_GT(mix_falls, 0);  // some fell on the mix course, and that cost them nothing
  EXPECT_GT(main_episodes, 0);
}

TEST(CurriculumMix, ConfigRoundTripsThroughWireAndTomlAndRefusesBadValues) {
  const config::EsConfig c = StumpMix(0.25);
  wire::EsConfigMsg m;
  const auto back = testing::ThroughTheWire(c, &m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->mix_share, 0.25);
  EXPECT_EQ(back->mix_obstacles, env::kStumpBit);
  EXPECT_EQ(back->mix_curriculum_start, 0.5);
  EXPECT_TRUE(proto::SameConfig(*back, c));
  EXPECT_FALSE(proto::SameConfig(StumpMix(0.5), c));
  // Without a mix course the fields stay unset: the bytes of older runs.
  wire::EsConfigMsg plain;
  proto::ToWire(SmallHardcore(), &plain);
  EXPECT_EQ(plain.mix_share(), 0.0);
  EXPECT_EQ(plain.mix_obstacles(), 0u);
  EXPECT_FALSE(plain.has_mix_curriculum_start());
  EXPECT_EQ(run::ConfigToToml(SmallHardcore()).find("mix_"), std::string::npos);

  const auto toml =
      run::ParseConfig<config::EsConfig>(run::ConfigToToml(c), "mix.toml", config::EsConfig{});
  ASSERT_TRUE(toml.ok()) << toml.status().message();
  EXPECT_TRUE(proto::SameConfig(*toml, c));
  EXPECT_FALSE(back->mix_fall_penalty.has_value());  // unset: the main course's
  EXPECT_FALSE(m.has_mix_fall_penalty());
  EXPECT_EQ(run::ConfigToToml(c).find("mix_fall_penalty"), std::string::npos);
  config::EsConfig shaped = c;
  shaped.mix_fall_penalty = false;
  const auto shaped_back = testing::ThroughTheWire(shaped);
  ASSERT_TRUE(shaped_back.ok()) << shaped_back.status().message();
  EXPECT_EQ(shaped_back->mix_fall_penalty, std::optional<bool>(false));
  EXPECT_FALSE(proto::SameConfig(shaped, c));
  const auto shaped_toml =
      run::ParseConfig<config::EsConfig>(run::ConfigToToml(shaped), "m.toml", config::EsConfig{});
  ASSERT_TRUE(shaped_toml.ok()) << shaped_toml.status().message();
  EXPECT_EQ(shaped_toml->mix_fall_penalty, std::optional<bool>(false));

  for (const char* text :
       {"hardcore = true\nmix_share = 1.5\nmix_obstacles = [\"stump\"]\n",
        "hardcore = true\nmix_obstacles = [\"stump\"]\n",                  // no share
        "mix_share = 0.5\nmix_obstacles = [\"stump\"]\n",                  // normal terrain
        "hardcore = true\nmix_share = 0.5\nmix_curriculum_start = 0.5\n",  // no ramp
        "hardcore = true\nmix_fall_penalty = false\n",                     // no share
        "hardcore = true\nmix_share = 0.5\nmix_fall_penalty = 0\n"}) {     // not a bool
    const auto bad = run::ParseConfig<config::EsConfig>(text, "bad.toml", config::EsConfig{});
    EXPECT_FALSE(bad.ok()) << text;
    if (!bad.ok()) {
      EXPECT_NE(bad.status().message().find("mix"), std::string::npos) << text;
    }
  }
  wire::EsConfigMsg bad = m;
  bad.set_mix_obstacles(8);
  EXPECT_FALSE(proto::FromWire(bad).ok());
}

config::A3cConfig SmallA3c() {
  config::A3cConfig c;
  c.hardcore = true;
  c.envs_per_learner = 8;
  c.n_steps = 8;
  c.eval_episodes = 2;
  return c;
}

TEST(CurriculumA3c, LearnerEpisodesRunItsCurriculum) {
  config::A3cConfig curriculum = SmallA3c();
  curriculum.curriculum_start = 0.0;
  curriculum.curriculum_steps = 1'000'000;
  worker::A3cLearner a(curriculum, 0), b(curriculum, 0), plain(SmallA3c(), 0);
  const auto init = a.model().InitParams(1);
  const std::vector<double> p(init.begin(), init.end());
  // The lidar sees the first obstacle from the start: flat ground looks different.
  const auto ra = a.Rollout(p), rb = b.Rollout(p), rp = plain.Rollout(p);
  EXPECT_EQ(ra.gradient, rb.gradient);
  EXPECT_NE(ra.gradient, rp.gradient);
}

TEST(CurriculumA3c, ServerEvaluationRunsTheTrueTask) {
  config::A3cConfig curriculum = SmallA3c();
  curriculum.curriculum_start = 0.0;
  curriculum.curriculum_steps = 1'000'000;
  curriculum.obstacles = env::kStumpBit;
  const auto evaluate = app::MakeA3cEvaluator();
  worker::A3cLearner learner(SmallA3c(), 0);
  const auto init = learner.model().InitParams(1);
  const std::vector<float> policy(init.begin(), init.begin() + learner.model().policy_params());
  const std::vector<float> mean(24, 0.0f), sd(24, 1.0f);
  const auto rc = evaluate(curriculum, policy, mean, sd);
  const auto rp = evaluate(SmallA3c(), policy, mean, sd);
  EXPECT_EQ(rc.mean, rp.mean);
  EXPECT_EQ(rc.steps, rp.steps);
}

}  // namespace
}  // namespace strider::common
