// The terrain curriculum (common/curriculum.h): the ramp, the config on the
// wire (unset = no curriculum, the bytes of runs made before it), the ES
// worker's training units on the curriculum's terrain and its validation
// units on the true task, the A3C learner's episodes on its own steps'
// terrain and the A3C server's evaluation on the true task.
#include "common/curriculum.h"

#include <cmath>

#include <gtest/gtest.h>

#include "app/a3c_evaluator.h"
#include "common/mlp.h"
#include "common/policy_shape.h"
#include "proto/convert.h"
#include "worker/a3c_learner.h"
#include "worker/unit_evaluator.h"

namespace strider::common {
namespace {

TEST(Curriculum, RampsLinearlyFromTheStartToOne) {
  EXPECT_EQ(CurriculumDifficulty(0.2, 10, 0), 0.2);
  EXPECT_DOUBLE_EQ(CurriculumDifficulty(0.2, 10, 5), 0.6);
  EXPECT_EQ(CurriculumDifficulty(0.2, 10, 10), 1.0);
  EXPECT_EQ(CurriculumDifficulty(0.2, 10, 1000), 1.0);
  EXPECT_EQ(CurriculumDifficulty(0.2, 0, 0), 1.0);  // no ramp: the true task
  EXPECT_EQ(CurriculumDifficulty(1.0, 10, 3), 1.0);
}

TEST(Curriculum, DefaultConfigsTrainOnTheTrueTask) {
  EXPECT_TRUE(EsTrainingTerrain(EsConfig{}, 0).reference());
  EXPECT_TRUE(A3cTrainingTerrain(A3cConfig{}, 0).reference());
  EsConfig c;
  c.hardcore = true;
  c.curriculum_start = 0.0;
  c.curriculum_generations = 4;
  c.obstacles = env::kPitBit;
  EXPECT_EQ(EsTrainingTerrain(c, 1),
            (env::TerrainOptions{.difficulty = 0.25, .obstacles = env::kPitBit}));
  EXPECT_EQ(EsTrainingTerrain(c, 4).difficulty, 1.0);
}

TEST(CurriculumWire, NoCurriculumLeavesTheNewFieldsUnset) {
  wire::EsConfigMsg es;
  proto::ToWire(EsConfig{}, &es);
  EXPECT_FALSE(es.has_curriculum_start());
  EXPECT_EQ(es.curriculum_generations(), 0u);
  EXPECT_EQ(es.obstacles(), 0u);
  wire::A3cConfigMsg a3c;
  proto::ToWire(A3cConfig{}, &a3c);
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
  EsConfig c;
  c.hardcore = true;
  c.curriculum_start = 0.0;  // set on the wire although it is proto3's default
  c.curriculum_generations = 9;
  c.obstacles = env::kStumpBit | env::kStairsBit;
  wire::EsConfigMsg m;
  proto::ToWire(c, &m);
  const auto back = proto::FromWire(m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(proto::SameEsConfig(*back, c));
  EXPECT_EQ(back->curriculum_start, 0.0);
  EXPECT_EQ(back->obstacles, c.obstacles);
  wire::EsConfigMsg bad = m;
  bad.set_obstacles(8);
  EXPECT_FALSE(proto::FromWire(bad).ok());
  bad = m;
  bad.set_curriculum_start(std::nan(""));
  EXPECT_FALSE(proto::FromWire(bad).ok());

  A3cConfig a;
  a.hardcore = true;
  a.curriculum_start = 0.5;
  a.curriculum_steps = 123456789;
  a.obstacles = env::kPitBit;
  wire::A3cConfigMsg am;
  proto::ToWire(a, &am);
  const auto aback = proto::FromWire(am);
  ASSERT_TRUE(aback.ok()) << aback.status().message();
  EXPECT_TRUE(proto::SameA3cConfig(*aback, a));
  am.set_curriculum_start(-1);
  EXPECT_FALSE(proto::FromWire(am).ok());
}

EsConfig SmallHardcore() {
  EsConfig c;
  c.hardcore = true;
  c.hidden = {8};
  c.max_episode_steps = 300;
  return c;
}

// One unit of `kind` (items 0 and 1) of generation `generation`, evaluated
// with `config` on initial parameters.
wire::UnitResult EvaluateUnit(const EsConfig& config, wire::UnitKind kind, uint64_t generation) {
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
  EsConfig curriculum = SmallHardcore();
  curriculum.curriculum_start = 0.0;  // generation 0: no obstacles at all
  curriculum.curriculum_generations = 10;
  const EsConfig plain = SmallHardcore();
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

A3cConfig SmallA3c() {
  A3cConfig c;
  c.hardcore = true;
  c.envs_per_learner = 8;
  c.n_steps = 8;
  c.eval_episodes = 2;
  return c;
}

TEST(CurriculumA3c, LearnerEpisodesRunItsCurriculum) {
  A3cConfig curriculum = SmallA3c();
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
  A3cConfig curriculum = SmallA3c();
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
