// The A3C run as its checkpoints record it: a push checked and taken into
// the parameter server, normaliser and counters; a checkpoint that resumes to
// the same run (through real files); a warm start that needs the same network
// (an A3C run's, or an ES policy's: the committed ES mixture walker).
#include "coordinator/a3c_run_record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "common/policy_network.h"
#include "proto/codec.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "tests/support/process.h"
#include "tests/support/resumed_run.h"
#include "tests/support/status_matchers.h"

namespace strider::coordinator {
namespace {

config::A3cConfig Small(uint64_t seed = 1) {
  config::A3cConfig c;
  c.hidden = {8};
  c.total_steps = 1000;
  c.seed = seed;
  return c;
}

Push GradientOf(const A3cRunRecord& run, uint64_t seq, uint64_t version) {
  return Push{"learner", seq, version,
              std::vector<double>(static_cast<size_t>(run.model.num_params()), 0.01)};
}

wire::A3cPush Rollout() {
  wire::A3cPush push;
  push.set_steps(100);
  push.add_episodes()->set_ret(1.5);
  push.add_episodes()->set_ret(-2.0);
  return push;
}

common::ObsStats Observations() {
  common::ObsStats s(common::kPolicyObsSize);
  for (size_t k = 0; k < s.sum.size(); ++k) {
    s.sum[k] = 5.0 * static_cast<double>(k);
    s.sumsq[k] = 100.0 + static_cast<double>(k * k);
  }
  s.count = 10;
  return s;
}

TEST(A3cRunRecord, APushTakenIsAppliedMergedAndCounted) {
  A3cRunRecord run(Small());
  const Push p = GradientOf(run, 1, 0);
  ASSERT_OK(run.Check(p));
  EXPECT_EQ(run.ps.version(), 0u);  // checked, not applied
  EXPECT_EQ(run.Take(p, Rollout(), Observations()), PushOutcome::kApplied);
  EXPECT_EQ(run.ps.version(), 1u);
  EXPECT_EQ(run.counters.env_steps, 100u);
  EXPECT_EQ(run.counters.episodes, 2u);
  EXPECT_EQ(run.obs_totals.count, 10);
  EXPECT_EQ(run.normalizer.mean()[1], 0.5f);
  EXPECT_DOUBLE_EQ(run.LrScale(), 0.9);  // 100 of 1000 steps done
  EXPECT_EQ(run.Params().version(), 1u);
  EXPECT_EQ(run.Snapshot(3.0).env_steps, 100u);
}

TEST(A3cRunRecord, PushesAgainstTheRulesAreCountedNotApplied) {
  A3cRunRecord run(Small());
  ASSERT_EQ(run.Take(GradientOf(run, 1, 0), Rollout(), Observations()), PushOutcome::kApplied);
  const Status again = run.Check(GradientOf(run, 1, 1));
  EXPECT_EQ(proto::RejectOf(again), proto::Reject::kDuplicate);
  EXPECT_EQ(again.message(), "seen already");
  const Status future = run.Check(GradientOf(run, 2, 7));
  EXPECT_EQ(proto::RejectOf(future), proto::Reject::kInvalid);
  EXPECT_EQ(future.message(), "gradient not finite, or computed on version 7 (the server is at 1)");
  EXPECT_EQ(run.ps.version(), 1u);
  EXPECT_EQ(run.ps.count(PushOutcome::kDuplicate), 1u);
  EXPECT_EQ(run.ps.count(PushOutcome::kInvalid), 1u);
}

TEST(A3cRunRecord, ACheckpointResumesToTheSameRun) {
  const std::string dir = testing::FreshDir("a3c_run_record_resume");
  A3cRunRecord run(Small());
  ASSERT_EQ(run.Take(GradientOf(run, 1, 0), Rollout(), Observations()), PushOutcome::kApplied);
  run.counters.pushes_total = 3;
  run.counters.next_learner_id = 2;
  run.counters.elapsed_before = 10;
  run.counters.best_eval = 7.5;
  A3cEvaluations evals{A3cEvaluator{}};
  evals.set_next_steps(250);
  ServerSocket socket;
  socket.set_run_id("run-a3c-1");
  socket.RestoreTraffic(300, 400);
  const wire::A3cCheckpoint made = MakeA3cCheckpoint(run, evals, socket);
  ASSERT_OK(run::SaveA3cCheckpoint(dir, made));

  A3cRunRecord back(config::A3cConfig{});  // the checkpoint's config is the one taken
  A3cEvaluations evals_back{A3cEvaluator{}};
  ServerSocket socket_back;
  ASSERT_OK(ResumeA3cRun(dir, /*fall_back=*/false, &back, &evals_back, &socket_back));
  EXPECT_EQ(back.config.hidden, std::vector<int>{8});
  EXPECT_EQ(back.ps.params(), run.ps.params());
  EXPECT_EQ(back.ps.version(), 1u);
  EXPECT_EQ(back.counters.env_steps, 100u);
  EXPECT_EQ(back.counters.episodes, 2u);
  EXPECT_EQ(back.counters.pushes_total, 3u);
  EXPECT_EQ(back.counters.next_learner_id, 2u);
  EXPECT_EQ(back.counters.elapsed_before, made.elapsed_seconds());
  EXPECT_EQ(back.counters.best_eval, 7.5);
  EXPECT_EQ(back.normalizer.mean(), run.normalizer.mean());
  EXPECT_EQ(evals_back.next_steps(), 250u);
  testing::ExpectSameRunAndTraffic(socket, socket_back);
  // The same checkpoint again, but for the seconds that passed.
  EXPECT_EQ(testing::BytesButSeconds(MakeA3cCheckpoint(back, evals_back, socket_back)),
            testing::BytesButSeconds(made));
}

TEST(A3cRunRecord, AWarmStartTakesTheParametersOfTheSameNetworkOnly) {
  const std::string dir = testing::FreshDir("a3c_run_record_warm");
  A3cRunRecord from(Small(/*seed=*/5));
  A3cEvaluations evals{A3cEvaluator{}};
  ServerSocket socket;
  const std::string path = dir + "/from.pb";
  ASSERT_OK(run::WriteCheckpointFile(path, MakeA3cCheckpoint(from, evals, socket)));

  A3cRunRecord run(Small(/*seed=*/6));
  ASSERT_NE(run.ps.params(), from.ps.params());
  ASSERT_OK(StartA3cRun(path, &run, &socket));
  EXPECT_EQ(run.ps.params(), from.ps.params());
  EXPECT_FALSE(socket.run_id().empty());

  config::A3cConfig wider = Small();
  wider.hidden = {16};
  A3cRunRecord other(wider);
  const Status s = StartA3cRun(path, &other, &socket);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("cannot warm-start from " + path + ": its policy is ", 0), 0u)
      << s.message();
}

// The committed hardcore walker (an ES mixture: lstm 32, gate 16, hidden
// [40, 40]) into an A3C mixture of its keys: the mean network takes its
// parameters float for float, log_std and the value net stay the run's own,
// the observation statistics are the ES run's. Another gate is refused,
// naming both networks.
TEST(A3cRunRecord, AWarmStartFromAnEsMixtureNeedsItsGate) {
  const std::string path =
      std::string(STRIDER_SOURCE_DIR) + "/docs/results/runs/es_hardcore_robust/checkpoints/best.pb";
  auto es = run::LoadCheckpoint(path);
  ASSERT_TRUE(es.ok()) << es.status().message();
  config::A3cConfig c = Small();
  c.hardcore = true;
  c.policy = common::PolicyKind::kMixture;
  c.lstm_size = 32;
  c.hidden = {40, 40};
  c.gate_hidden = 16;
  A3cRunRecord run(c);
  const std::vector<float> init = run.ps.params();
  ServerSocket socket;
  ASSERT_OK(StartA3cRun(path, &run, &socket));
  const std::vector<float>& p = run.ps.params();
  ASSERT_EQ(run.model.policy_params(), es->params_size());
  EXPECT_TRUE(std::equal(es->params().begin(), es->params().end(), p.begin()));
  EXPECT_TRUE(std::equal(p.begin() + run.model.policy_params(), p.end(),
                         init.begin() + run.model.policy_params()));
  EXPECT_EQ(run.obs_totals.count, es->obs_totals().count());

  c.gate_hidden = 8;
  A3cRunRecord other(c);
  const Status s = StartA3cRun(path, &other, &socket);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("its ES policy is mixture of lstm 32, gate 16, history 1, hidden "
                             "[40, 40], this run's mean network mixture of lstm 32, gate 8"),
            std::string::npos)
      << s.message();
}

// configs/a3c_hardcore_mixture_critic.toml (stage 1) and
// a3c_hardcore_mixture.toml (stage 2) are the committed walker's network:
// stage 1 warm-starts from it and trains the critic only, and stage 2, which
// starts from stage 1's checkpoint, has the same network (so that checkpoint
// fits it), and would take the ES walker as well.
TEST(A3cRunRecord, TheMixtureConfigsWarmStartFromTheCommittedWalker) {
  const std::string source(STRIDER_SOURCE_DIR);
  auto critic = run::LoadConfigFile<config::A3cConfig>(
      source + "/configs/a3c_hardcore_mixture_critic.toml", {});
  auto policy =
      run::LoadConfigFile<config::A3cConfig>(source + "/configs/a3c_hardcore_mixture.toml", {});
  ASSERT_TRUE(critic.ok()) << critic.status().message();
  ASSERT_TRUE(policy.ok()) << policy.status().message();
  EXPECT_TRUE(critic->hardcore && policy->hardcore);
  EXPECT_EQ(critic->value_warmup_steps, critic->total_steps);  // the policy held throughout
  EXPECT_EQ(policy->value_warmup_steps, 0u);
  EXPECT_EQ(common::DescribePolicy(*critic), common::DescribePolicy(*policy));
  for (const config::A3cConfig* c : {&*critic, &*policy}) {
    A3cRunRecord run(*c);
    ServerSocket socket;
    const Status s = StartA3cRun(
        source + "/docs/results/runs/es_hardcore_robust/checkpoints/best.pb", &run, &socket);
    EXPECT_TRUE(s.ok()) << s.message();
  }
}

}  // namespace
}  // namespace strider::coordinator
