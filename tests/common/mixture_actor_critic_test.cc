// The mixture actor-critic (common/mixture_mean.h in common/actor_critic.h):
// its layout is ES's MixturePolicy's, its mean that policy's (float) to 1e-5
// on random inputs and over 400 steps of the committed hardcore walker's
// real episode; the step-by-step forward is the loss's; the hand-written
// gradient through time matches central finite differences block by block
// (each expert's Wx, Wh, b and head layers, scale, shift, the gate's layers,
// log_std, the value net's layers) over sequences with episode ends inside,
// a nonzero initial state and B's input clamped in places; the value loss
// reaches no mean-network parameter; an episode end is as two sequences.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "common/actor_critic.h"
#include "common/mixture_policy.h"
#include "common/noise.h"
#include "common/obs_transform.h"
#include "common/policy_network.h"
#include "env/walker.h"
#include "tests/support/actor_critic_checks.h"
#include "tests/support/finite_difference.h"
#include "tests/support/status_matchers.h"
#include "worker/checkpoint_policy.h"

namespace strider::common {
namespace {

constexpr int kN = 5, kH = 4, kA = 3, kHead = 6, kGate = 3;

ActorCriticShape Shape() {
  ActorCriticShape s;
  s.obs_dim = kN;
  s.action_dim = kA;
  s.policy_hidden = {kHead};
  s.value_hidden = {4};
  s.lstm_size = kH;
  s.gate_hidden = kGate;
  return s;
}

MixtureShape EsShape() {
  return MixtureShape{
      .expert = LstmShape{.input = kN, .cell = kH, .head_hidden = {kHead}, .output = kA},
      .gate_hidden = kGate};
}

Eigen::MatrixXd Random(int rows, int cols, uint64_t index, double scale) {
  return testing::RandomMatrix(rows, cols, 23, index, scale);
}

// E sequences of T steps; environment 0's episode ends at step 2, 1's at 4.
// The inputs are large enough that B's input clamps in places.
ActorCriticBatch Sequences(int envs, int steps) {
  return testing::RandomSequences(23, envs, steps, kN, kA, 2 * kH, 2.0);
}

// Initial parameters moved off their special start (forget biases, small
// head outputs, scale 1 and shift 0, equal log-stds).
std::vector<double> Params(const ActorCritic& ac) {
  const std::vector<float> f = ac.InitParams(3);
  std::vector<double> p(f.begin(), f.end());
  const Eigen::MatrixXd jitter = Random(1, ac.num_params(), 6, 0.3);
  for (int k = 0; k < ac.policy_params(); ++k) p[static_cast<size_t>(k)] += jitter(0, k);
  const MixturePolicy es(EsShape());
  for (int k = 0; k < kN; ++k) {
    p[static_cast<size_t>(es.scale_offset() + k)] = 1.4 + 0.1 * k;
    p[static_cast<size_t>(es.shift_offset() + k)] = 0.4 - 0.2 * k;
  }
  for (int k = 0; k < kA; ++k) p[static_cast<size_t>(ac.policy_params() + k)] = -0.3 + 0.2 * k;
  return p;
}

TEST(MixtureActorCritic, LayoutIsTheEsMixturesThenLogStdAndTheValueNet) {
  const ActorCritic ac(Shape());
  const MixturePolicy es(EsShape());
  EXPECT_TRUE(ac.recurrent());
  EXPECT_TRUE(ac.mixture());
  EXPECT_EQ(ac.state_size(), 2 * kH);
  EXPECT_EQ(ac.policy_params(), es.num_params());
  const int value = (4 * (kN + 2 * kH) + 4) + (4 + 1);  // reads [x ; hA' ; hB']
  EXPECT_EQ(ac.num_params(), es.num_params() + kA + value);
  const std::vector<float> p = ac.InitParams(1);
  for (int k = 0; k < kN; ++k) {
    EXPECT_EQ(p[static_cast<size_t>(es.scale_offset() + k)], 1.0f);
    EXPECT_EQ(p[static_cast<size_t>(es.shift_offset() + k)], 0.0f);
  }
  for (int k = 0; k < 4 * kH; ++k) {  // each expert's forget bias starts at 1
    const float want = k >= kH && k < 2 * kH ? 1.0f : 0.0f;
    EXPECT_EQ(p[static_cast<size_t>(4 * kH * (kN + kH) + k)], want) << k;
    EXPECT_EQ(p[static_cast<size_t>(es.b_offset() + 4 * kH * (kN + kH) + k)], want) << k;
  }
  for (int k = 0; k < kA; ++k) EXPECT_EQ(p[static_cast<size_t>(ac.policy_params() + k)], -0.5f);
}

// On random inputs with the state carried: the mean is MixturePolicy::Step
// (float, DetTanh) to 1e-5, and h is [hA | hB] as the ES state holds them.
TEST(MixtureActorCritic, MeanIsTheEsMixturePolicy) {
  const ActorCritic ac(Shape());
  const MixturePolicy es(EsShape());
  const std::vector<double> p = Params(ac);
  ASSERT_EQ(ac.state_size(), 2 * kH);
  testing::ExpectMeanIsTheEsPolicy(
      ac, es, p, 12, [](int t) { return Random(1, kN, 30 + static_cast<uint64_t>(t), 2.5); },
      [](const LstmState& state, const std::vector<float>& es_state) {
        // ES's state is [hA | cA | hB | cB].
        for (int k = 0; k < kH; ++k) {
          EXPECT_NEAR(state.h(0, k), es_state[static_cast<size_t>(k)], 1e-5);
          EXPECT_NEAR(state.c(0, k), es_state[static_cast<size_t>(kH + k)], 1e-5);
          EXPECT_NEAR(state.h(0, kH + k), es_state[static_cast<size_t>(2 * kH + k)], 1e-5);
          EXPECT_NEAR(state.c(0, kH + k), es_state[static_cast<size_t>(3 * kH + k)], 1e-5);
        }
      });
}

// Step by step (state reset after an episode end, as the learner does) gives
// the values the loss computes on the same sequences.
TEST(MixtureActorCritic, StepwiseForwardIsTheLossForward) {
  const ActorCritic ac(Shape());
  testing::ExpectStepwiseValueLossIsTheLoss(ac, Params(ac), Sequences(2, 7));
}

TEST(MixtureActorCritic, GradientThroughTimeMatchesFiniteDifferencesForEveryBlock) {
  const ActorCritic ac(Shape());
  const MixturePolicy es(EsShape());
  const std::vector<double> p = Params(ac);
  const ActorCriticBatch batch = Sequences(2, 7);
  int clamped = 0;  // B's input held by the clamp somewhere, so its zero slope is checked too
  for (int r = 0; r < batch.obs.rows(); ++r)
    for (int k = 0; k < kN; ++k) {
      const double v = batch.obs(r, k) * p[static_cast<size_t>(es.scale_offset() + k)] +
                       p[static_cast<size_t>(es.shift_offset() + k)];
      clamped += std::abs(v) > 5 ? 1 : 0;
    }
  EXPECT_GT(clamped, 3);
  EXPECT_LT(clamped, batch.obs.size() / 2);
  // The mean network's blocks are checked against the loss without the value term.
  std::vector<testing::GradientBlock> blocks;
  for (const char* expert : {"A", "B"}) {
    const int o0 = std::string(expert) == "A" ? 0 : es.b_offset();
    const int wx = o0 + 4 * kH * kN, wh = wx + 4 * kH * kH, b = wh + 4 * kH;
    const std::string e(expert);
    blocks.insert(blocks.end(),
                  {{e + " Wx", o0, wx, true}, {e + " Wh", wx, wh, true}, {e + " b", wh, b, true}});
    testing::AddLayerBlocks(e + " head", b, kN + kH, {kHead, kA}, true, &blocks);
  }
  const int g0 = es.gate_offset(), ls = ac.policy_params();
  blocks.insert(blocks.end(), {{"scale", es.scale_offset(), es.shift_offset(), true},
                               {"shift", es.shift_offset(), g0, true}});
  ASSERT_EQ(testing::AddLayerBlocks("gate", g0, kN, {kGate, 1}, true, &blocks), ls);
  blocks.push_back({"log_std", ls, ls + kA, false});
  ASSERT_EQ(
      testing::AddLayerBlocks("value", ac.value_offset(), kN + 2 * kH, {4, 1}, false, &blocks),
      ac.num_params());
  // Central differences with a step of 1e-5: the loss is of order 10, so
  // 1e-6 would leave a rounding floor of about 1e-9, 1e-6 of the smallest
  // block's largest entry (B's Wh, below 1e-3).
  const double worst = testing::ExpectGradientMatchesFiniteDifferences(
      ac, p, batch, {.value_coeff = 0.4, .entropy_coeff = 0.01}, blocks, 1e-5);
  std::printf("%zu blocks, %d of %d inputs of B clamped: largest relative error %.2g\n",
              blocks.size(), clamped, static_cast<int>(batch.obs.size()), worst);
}

// The value loss reaches no parameter of the mean network (both h' are
// constants to it): their gradient is the same bits with and without it.
TEST(MixtureActorCritic, ValueLossLeavesThePolicyGradientAlone) {
  const ActorCritic ac(Shape());
  testing::ExpectValueLossLeavesThePolicyGradientAlone(ac, Params(ac), Sequences(2, 5));
}

// No gradient crosses an episode end, in either expert.
TEST(MixtureActorCritic, AnEpisodeEndIsAsTwoSequences) {
  const ActorCritic ac(Shape());
  testing::ExpectAnEpisodeEndIsAsTwoSequences(ac, Params(ac), Sequences(1, 6), 3);
}

// The committed hardcore walker (an ES mixture, hidden [40, 40], lstm 32,
// gate 16) as the mean of the A3C network of the same keys: over 400 steps of
// a real hardcore episode (the float policy acting, its normaliser), the
// double mean is the float action to 1e-5 at every step.
TEST(MixtureActorCritic, MeanIsTheCommittedEsMixtureOverARealEpisode) {
  auto walker_policy =
      worker::LoadCheckpointPolicy(std::string(STRIDER_SOURCE_DIR) +
                                   "/docs/results/runs/es_hardcore_robust/checkpoints/best.pb");
  ASSERT_TRUE(walker_policy.ok()) << walker_policy.status().message();
  const config::EsConfig& es_config = walker_policy->config;
  ASSERT_EQ(es_config.policy, PolicyKind::kMixture);
  ActorCriticShape shape;
  shape.obs_dim = 24 * es_config.history;
  shape.policy_hidden = es_config.hidden;
  shape.value_hidden = es_config.hidden;
  shape.lstm_size = es_config.lstm_size;
  shape.gate_hidden = es_config.gate_hidden;
  const ActorCritic ac(shape);
  ASSERT_EQ(ac.policy_params(), static_cast<int>(walker_policy->params.size()));
  std::vector<float> init = ac.InitParams(1);
  std::copy(walker_policy->params.begin(), walker_policy->params.end(), init.begin());
  const std::vector<double> p(init.begin(), init.end());

  const PolicyNetwork net(es_config);
  std::vector<float> es_state(static_cast<size_t>(net.state_size()), 0.0f), in(24);
  LstmState state = LstmState::Zero(1, ac.state_size());
  env::BipedalWalker walker(env::WalkerOptions{.hardcore = true});
  env::Observation obs = walker.Reset(12345);
  Eigen::MatrixXd x(1, 24), mean;
  double worst = 0, largest = 0;
  int steps = 0;
  for (; steps < 400; ++steps) {
    TransformObs(ObsTransform::kNormalize, walker_policy->normalizer, obs.data(), in.data());
    for (int k = 0; k < 24; ++k) x(0, k) = in[static_cast<size_t>(k)];
    float a[4];
    net.Step(walker_policy->params.data(), in.data(), es_state.data(), a);
    ac.Step(p, x, &state, &mean, nullptr);
    for (int k = 0; k < 4; ++k) {
      worst = std::max(worst, std::abs(mean(0, k) - a[k]));
      largest = std::max(largest, std::abs(static_cast<double>(a[k])));
    }
    const auto r = walker.Step(env::Action{a[0], a[1], a[2], a[3]});
    ASSERT_OK(r);
    obs = r->obs;
    if (r->terminated || r->truncated) break;
  }
  std::printf("%d steps: largest difference %.2g, largest action %.2f\n", steps, worst, largest);
  EXPECT_GE(steps, 300);
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(largest, 0.5);
}

}  // namespace
}  // namespace strider::common
