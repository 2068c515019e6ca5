// common::PolicyRunner on real walker episodes: the MLP path is the old
// pipeline bit for bit, an LSTM's state restarts at every episode, nothing is
// allocated per step, and an MLP checkpoint warm-started into an LSTM run
// (with or without convolutions before its cell) acts exactly as the MLP
// (coordinator::EsState::WarmStartFrom on the committed policy), while other
// units or input transforms are refused.
#include "common/policy_runner.h"

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/es_seeds.h"
#include "common/mlp.h"
#include "common/noise.h"
#include "coordinator/es_state.h"
#include "env/walker.h"
#include "proto/convert.h"
#include "run/run_files.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/status_matchers.h"
#include "worker/episode_runner.h"

namespace strider::common {
namespace {

const std::string kCommitted = std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb";

bool SameBits(const PolicyAction& a, const PolicyAction& b) {
  return std::memcmp(a.data(), b.data(), sizeof(a)) == 0;
}

env::Action ToEnv(const PolicyAction& a) { return env::Action{a[0], a[1], a[2], a[3]}; }

// A normaliser with a non-trivial mean and std, so that it matters.
ObsNormalizer SomeNormalizer() {
  ObsNormalizer n(kPolicyObsSize);
  std::vector<float> mean(kPolicyObsSize), std(kPolicyObsSize);
  for (int k = 0; k < kPolicyObsSize; ++k) {
    mean[k] = 0.01f * static_cast<float>(k % 5);
    std[k] = 0.5f + 0.1f * static_cast<float>(k % 3);
  }
  n.Set(mean, std);
  return n;
}

std::vector<float> RandomParams(const config::EsConfig& c, uint64_t seed, float scale) {
  std::vector<float> p(static_cast<size_t>(PolicyNumParams(c)));
  NoiseSource(seed).Fill(0, 0, p.data(), p.size());
  for (float& v : p) v *= scale;
  return p;
}

// The actions of one episode on `seed`, stepping with them, until it ends or
// `max_steps`.
std::vector<PolicyAction> Episode(PolicyRunner& runner, const float* params,
                                  const ObsNormalizer& norm, uint64_t seed, int max_steps) {
  env::BipedalWalker w(env::WalkerOptions{});
  std::vector<PolicyAction> out = {runner.Reset(params, norm, w.Reset(seed).data())};
  while (static_cast<int>(out.size()) < max_steps) {
    const auto r = w.Step(ToEnv(out.back()));
    if (r->terminated || r->truncated) break;
    out.push_back(runner.Act(r->obs.data()));
  }
  return out;
}

// The MLP pipeline as worker::EpisodeRunner wrote it before the runner:
// normalise, stack (zero-padded at the reset), Mlp::Forward.
TEST(PolicyRunner, MlpIsTheOldPipelineBitForBit) {
  config::EsConfig c;
  c.history = 3;
  const auto params = RandomParams(c, 4, 0.2f);
  const ObsNormalizer norm = SomeNormalizer();
  PolicyRunner runner(c);
  const Mlp mlp(PolicyShape(c));
  std::vector<float> stack(3 * kPolicyObsSize, 0.0f), n(kPolicyObsSize);
  env::BipedalWalker w(env::WalkerOptions{});
  env::Observation obs = w.Reset(3);
  PolicyAction got = runner.Reset(params.data(), norm, obs.data());
  for (int t = 0;; ++t) {
    norm.Apply(obs.data(), n.data());
    std::copy(stack.begin() + kPolicyObsSize, stack.end(), stack.begin());
    std::copy(n.begin(), n.end(), stack.end() - kPolicyObsSize);
    PolicyAction want;
    mlp.Forward(params.data(), stack.data(), want.data());
    ASSERT_TRUE(SameBits(got, want)) << "step " << t;
    const auto r = w.Step(ToEnv(got));
    if (r->terminated || r->truncated || t == 300) break;
    obs = r->obs;
    got = runner.Act(obs.data());
  }
}

TEST(PolicyRunner, LstmStateStartsAtZeroEveryEpisode) {
  config::EsConfig c;
  c.policy = PolicyKind::kLstm;
  c.lstm_size = 8;
  const auto params = RandomParams(c, 6, 0.5f);
  const ObsNormalizer norm = SomeNormalizer();
  PolicyRunner fresh(c), used(c);
  Episode(used, params.data(), norm, 1, 200);  // leaves a state behind
  EXPECT_EQ(Episode(used, params.data(), norm, 2, 200),
            Episode(fresh, params.data(), norm, 2, 200));
  // The state does carry within an episode: the same observation again gives
  // another action.
  env::BipedalWalker w(env::WalkerOptions{});
  const env::Observation obs = w.Reset(2);
  const PolicyAction first = fresh.Reset(params.data(), norm, obs.data());
  EXPECT_FALSE(SameBits(first, fresh.Act(obs.data())));
  EXPECT_TRUE(SameBits(first, fresh.Reset(params.data(), norm, obs.data())));
}

TEST(PolicyRunner, ResetAndActAllocateNothing) {
  for (PolicyKind kind : {PolicyKind::kMlp, PolicyKind::kLstm}) {
    config::EsConfig c;
    c.policy = kind;
    c.history = 2;
    const auto params = RandomParams(c, 8, 0.3f);
    const ObsNormalizer norm = SomeNormalizer();
    PolicyRunner runner(c);
    env::BipedalWalker w(env::WalkerOptions{});
    const env::Observation obs = w.Reset(0);
    runner.Reset(params.data(), norm, obs.data());
    const long before = testing::MallocCount();
    for (int e = 0; e < 3; ++e) {
      runner.Reset(params.data(), norm, obs.data());
      for (int t = 0; t < 100; ++t) runner.Act(obs.data());
    }
    EXPECT_EQ(testing::MallocCount() - before, 0) << PolicyKindName(kind);
  }
}

wire::EsCheckpoint Committed() {
  auto ckpt = run::LoadCheckpoint(kCommitted);
  EXPECT_TRUE(ckpt.ok()) << ckpt.status().message();
  return ckpt.ok() ? *ckpt : wire::EsCheckpoint{};
}

// The committed walker's checkpoint (*ckpt), its config (*mlp, an MLP's),
// and that config made an LSTM of `lstm_size` (*lstm), to warm-start.
void CommittedMlpAndLstm(int lstm_size, wire::EsCheckpoint* ckpt, config::EsConfig* mlp,
                         config::EsConfig* lstm) {
  *ckpt = Committed();
  const auto mlp_config = proto::FromWire(ckpt->config());
  ASSERT_OK(mlp_config);
  ASSERT_EQ(mlp_config->policy, PolicyKind::kMlp);
  *mlp = *lstm = *mlp_config;
  lstm->policy = PolicyKind::kLstm;
  lstm->lstm_size = lstm_size;
}

TEST(PolicyRunner, MlpWarmStartedIntoAnLstmActsAsTheMlpOverAnEpisode) {
  wire::EsCheckpoint ckpt;
  config::EsConfig mlp_config, lstm_config;
  ASSERT_NO_FATAL_FAILURE(CommittedMlpAndLstm(16, &ckpt, &mlp_config, &lstm_config));
  coordinator::EsState state(lstm_config);
  ASSERT_OK(state.WarmStartFrom(ckpt));
  ASSERT_EQ(static_cast<int>(state.params().size()), PolicyNumParams(lstm_config));

  ObsNormalizer norm(kPolicyObsSize);
  norm.Update(*proto::FromWire(ckpt.obs_totals(), kPolicyObsSize));
  const std::vector<float> mlp_params(ckpt.params().begin(), ckpt.params().end());
  PolicyRunner mlp(mlp_config), lstm(lstm_config);
  env::BipedalWalker w(env::WalkerOptions{});
  const uint64_t seed = ValidationEnvSeed(0);
  env::Observation obs = w.Reset(seed);
  PolicyAction a = mlp.Reset(mlp_params.data(), norm, obs.data());
  PolicyAction b = lstm.Reset(state.params().data(), norm, obs.data());
  int steps = 0;
  for (;;) {
    ASSERT_TRUE(SameBits(a, b)) << "step " << steps;
    const auto r = w.Step(ToEnv(a));
    ++steps;
    if (r->terminated || r->truncated) break;
    a = mlp.Act(r->obs.data());
    b = lstm.Act(r->obs.data());
  }
  EXPECT_GT(steps, 1000);  // the committed walker walks to the end of the course

  // And through the ES evaluator: the same return, to the bit.
  worker::PolicySnapshot snap;
  snap.normalizer = norm;
  worker::EpisodeRunner er_mlp(mlp_config), er_lstm(lstm_config);
  const auto r1 = er_mlp.Run(mlp_params.data(), snap, seed, 0, true, nullptr);
  const auto r2 = er_lstm.Run(state.params().data(), snap, seed, 0, true, nullptr);
  EXPECT_EQ(r1.ret, r2.ret);
  EXPECT_EQ(r1.steps, r2.steps);
  EXPECT_GT(r1.ret, 300);
}

// The head reads the raw input, so the MLP fits an LSTM with convolutions
// too: they and the cell start from the run's own initial parameters.
TEST(PolicyRunner, MlpWarmStartedIntoAConvLstmActsAsTheMlp) {
  wire::EsCheckpoint ckpt;
  config::EsConfig mlp_config, conv;
  ASSERT_NO_FATAL_FAILURE(CommittedMlpAndLstm(8, &ckpt, &mlp_config, &conv));
  conv.conv = {6, 4};
  conv.conv_kernels = {3, 2};
  ASSERT_TRUE(config::ValidateEsConfig(conv).ok()) << config::ValidateEsConfig(conv).message();
  coordinator::EsState state(conv);
  ASSERT_OK(state.WarmStartFrom(ckpt));
  const std::vector<float> mlp_params(ckpt.params().begin(), ckpt.params().end());
  ObsNormalizer norm(kPolicyObsSize);
  norm.Update(*proto::FromWire(ckpt.obs_totals(), kPolicyObsSize));
  PolicyRunner mlp(mlp_config), lstm(conv);
  const auto want = Episode(mlp, mlp_params.data(), norm, ValidationEnvSeed(1), 400);
  const auto got = Episode(lstm, state.params().data(), norm, ValidationEnvSeed(1), 400);
  ASSERT_EQ(got.size(), want.size());
  for (size_t t = 0; t < want.size(); ++t) ASSERT_TRUE(SameBits(got[t], want[t])) << "step " << t;

  // Another activation, mean output or input transform is another function.
  for (auto change : {+[](config::EsConfig* c) { c->activation = Activation::kLeakyRelu; },
                      +[](config::EsConfig* c) { c->mean_output = MeanOutput::kSoftsign; },
                      +[](config::EsConfig* c) { c->obs_transform = ObsTransform::kClipScale; }}) {
    config::EsConfig other = conv;
    change(&other);
    const Status err = coordinator::EsState(other).WarmStartFrom(ckpt);
    ASSERT_FALSE(err.ok());
    EXPECT_NE(err.message().find(DescribePolicy(other)), std::string::npos) << err.message();
    EXPECT_NE(err.message().find("activation, mean_output and obs_transform"), std::string::npos)
        << err.message();
  }
  // A convolutional LSTM goes into the same one only.
  wire::EsCheckpoint conv_ckpt;
  state.SaveTo(&conv_ckpt);
  config::EsConfig wider = conv;
  wider.conv = {6, 5};
  EXPECT_FALSE(coordinator::EsState(wider).WarmStartFrom(conv_ckpt).ok());
  config::EsConfig same = conv;
  same.seed = 99;
  coordinator::EsState again(same);
  ASSERT_OK(again.WarmStartFrom(conv_ckpt));
  EXPECT_EQ(again.params(), state.params());
}

TEST(PolicyRunner, WarmStartRefusesOtherNetworksNamingBoth) {
  wire::EsCheckpoint ckpt;
  config::EsConfig mlp_config, lstm2;
  ASSERT_NO_FATAL_FAILURE(CommittedMlpAndLstm(32, &ckpt, &mlp_config, &lstm2));
  lstm2.history = mlp_config.history + 1;
  coordinator::EsState s(lstm2);
  const auto before = s.params();
  const auto err = s.WarmStartFrom(ckpt);
  ASSERT_FALSE(err.ok());
  EXPECT_NE(err.message().find("mlp, history 1"), std::string::npos) << err.message();
  EXPECT_NE(err.message().find("lstm 32, history 2"), std::string::npos) << err.message();
  EXPECT_EQ(s.params(), before);

  // An LSTM checkpoint goes into the same LSTM only: not into an MLP, nor
  // into another cell size.
  config::EsConfig lstm = mlp_config;
  lstm.policy = PolicyKind::kLstm;
  lstm.lstm_size = 4;
  wire::EsCheckpoint lstm_ckpt;
  coordinator::EsState(lstm).SaveTo(&lstm_ckpt);
  EXPECT_FALSE(coordinator::EsState(mlp_config).WarmStartFrom(lstm_ckpt).ok());
  config::EsConfig lstm5 = lstm;
  lstm5.lstm_size = 5;
  EXPECT_FALSE(coordinator::EsState(lstm5).WarmStartFrom(lstm_ckpt).ok());
  config::EsConfig lstm_seed = lstm;
  lstm_seed.seed = 99;
  coordinator::EsState same(lstm_seed);
  ASSERT_OK(same.WarmStartFrom(lstm_ckpt));
  EXPECT_EQ(same.params(), coordinator::EsState(lstm).params());
}

}  // namespace
}  // namespace strider::common
