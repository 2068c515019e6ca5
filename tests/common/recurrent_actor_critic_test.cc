// The recurrent (LSTM) actor-critic: its parameter layout against a naive
// cell and common::Mlp as the head, the step-by-step forward against the
// loss's, and the hand-written gradient through time against central finite
// differences block by block (Wx, Wh, b, the head's layers, log_std, the
// value net's layers) over sequences with an episode end inside and a
// nonzero initial state; and the same with convolutions before the cell,
// leaky ReLU hidden layers and a softsign mean (the convolutions' layers as
// blocks too), whose mean is the ES float LSTM policy of the same keys.
#include <cmath>

#include <gtest/gtest.h>

#include "common/actor_critic.h"
#include "common/lstm_policy.h"
#include "common/mlp.h"
#include "common/noise.h"
#include "tests/support/actor_critic_checks.h"
#include "tests/support/finite_difference.h"

namespace strider::common {
namespace {

constexpr int kN = 5, kH = 4, kA = 3;  // input, LSTM state, actions

ActorCriticShape Shape() {
  ActorCriticShape s;
  s.obs_dim = kN;
  s.action_dim = kA;
  s.policy_hidden = {6};
  s.value_hidden = {4};
  s.lstm_size = kH;
  return s;
}

Eigen::MatrixXd Random(int rows, int cols, uint64_t index, double scale) {
  return testing::RandomMatrix(rows, cols, 17, index, scale);
}

// E sequences of T steps of n inputs; environment 0's episode ends at step
// 2, 1's at 4.
ActorCriticBatch Sequences(int envs, int steps, int n = kN) {
  return testing::RandomSequences(17, envs, steps, n, kA, kH, 1.0);
}

// Initial parameters moved off their special start (the forget bias, the
// head's small output layer, equal log-stds).
std::vector<double> Params(const ActorCritic& ac) {
  const std::vector<float> f = ac.InitParams(3);
  std::vector<double> p(f.begin(), f.end());
  const Eigen::MatrixXd jitter = Random(1, ac.num_params(), 6, 0.2);
  for (int k = 0; k < ac.policy_params(); ++k) p[static_cast<size_t>(k)] += jitter(0, k);
  for (int k = 0; k < kA; ++k) p[static_cast<size_t>(ac.policy_params() + k)] = -0.3 + 0.2 * k;
  return p;
}

double Sig(double v) { return 0.5 + 0.5 * std::tanh(0.5 * v); }

// With convolutions: 2 frames of 5 features, conv [3, 2] kernels [3, 2]
// (lengths 5, 5, 6: F = 12), leaky ReLU hidden layers, a softsign mean.
constexpr int kFrames = 2, kFeatures = 5, kConvIn = kFrames * kFeatures, kF = 2 * 6;

ActorCriticShape ConvLstmShape() {
  ActorCriticShape s = Shape();
  s.obs_dim = kConvIn;
  s.conv =
      ConvShape{.channels = kFrames, .length = kFeatures, .filters = {3, 2}, .kernels = {3, 2}};
  s.hidden_unit = Unit::kLeakyRelu;
  s.mean_unit = Unit::kSoftsign;
  return s;
}

TEST(RecurrentActorCritic, ParameterCountAndInitialisation) {
  const ActorCritic ac(Shape());
  const int cell = 4 * kH * (kN + kH + 1);
  const int head = (6 * (kN + kH) + 6) + (kA * 6 + kA);
  const int value = (4 * (kN + kH) + 4) + (1 * 4 + 1);
  EXPECT_TRUE(ac.recurrent());
  EXPECT_EQ(ac.policy_params(), cell + head);
  EXPECT_EQ(ac.value_offset(), cell + head + kA);
  EXPECT_EQ(ac.num_params(), cell + head + kA + value);
  const auto p = ac.InitParams(1);
  const int b = 4 * kH * (kN + kH);
  for (int k = 0; k < 4 * kH; ++k) {
    EXPECT_EQ(p[static_cast<size_t>(b + k)], k >= kH && k < 2 * kH ? 1.0f : 0.0f) << k;
  }
  for (int k = 0; k < kA; ++k) EXPECT_EQ(p[static_cast<size_t>(cell + head + k)], -0.5f);
  // The head's output layer starts small: the initial mean is near 0.
  LstmState s = LstmState::Zero(8, kH);
  Eigen::MatrixXd mean;
  const std::vector<double> pd(p.begin(), p.end());
  for (int t = 0; t < 5; ++t) {
    ac.Step(pd, Random(8, kN, 10 + static_cast<uint64_t>(t), 3.0), &s, &mean, nullptr);
    EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.1);
  }
}

// The layout contract with the ES LSTM policy: a naive cell over
// [Wx][Wh][b] (gates i, f, g, o), then common::Mlp (float) as the head over
// [x ; h'], gives Step's means over a few steps with the state carried.
TEST(RecurrentActorCritic, MeanIsANaiveCellThenTheMlpHead) {
  const ActorCritic ac(Shape());
  const std::vector<double> p = Params(ac);
  const Mlp head(MlpShape{.input = kN + kH, .hidden = {6}, .output = kA});
  const int cell = 4 * kH * (kN + kH + 1);
  ASSERT_EQ(cell + head.num_params(), ac.policy_params());
  std::vector<float> head_params(p.begin() + cell, p.begin() + ac.policy_params());
  LstmState s = LstmState::Zero(1, kH);
  std::vector<double> h(kH, 0.0), c(kH, 0.0);
  Eigen::MatrixXd mean;
  for (int t = 0; t < 6; ++t) {
    const Eigen::MatrixXd x = Random(1, kN, 20 + static_cast<uint64_t>(t), 1.5);
    ac.Step(p, x, &s, &mean, nullptr);
    std::vector<double> z(4 * kH);
    for (int j = 0; j < 4 * kH; ++j) {
      z[j] = p[static_cast<size_t>(4 * kH * (kN + kH) + j)];
      for (int k = 0; k < kN; ++k) z[j] += p[static_cast<size_t>(j * kN + k)] * x(0, k);
      for (int k = 0; k < kH; ++k) z[j] += p[static_cast<size_t>(4 * kH * kN + j * kH + k)] * h[k];
    }
    std::vector<float> in(kN + kH), out(kA);
    for (int k = 0; k < kN; ++k) in[static_cast<size_t>(k)] = static_cast<float>(x(0, k));
    for (int j = 0; j < kH; ++j) {
      const double i = Sig(z[j]), f = Sig(z[kH + j]), g = std::tanh(z[2 * kH + j]);
      const double o = Sig(z[3 * kH + j]);
      c[j] = f * c[j] + i * g;
      h[j] = o * std::tanh(c[j]);
      in[static_cast<size_t>(kN + j)] = static_cast<float>(h[j]);
      EXPECT_NEAR(s.h(0, j), h[j], 1e-12);
      EXPECT_NEAR(s.c(0, j), c[j], 1e-12);
    }
    head.Forward(head_params.data(), in.data(), out.data());
    for (int k = 0; k < kA; ++k) EXPECT_NEAR(mean(0, k), out[static_cast<size_t>(k)], 1e-5);
  }
}

// Step by step (state reset after an episode end, as the learner does) gives
// the values the loss computes on the same sequences.
TEST(RecurrentActorCritic, StepwiseForwardIsTheLossForward) {
  const ActorCritic ac(Shape());
  testing::ExpectStepwiseValueLossIsTheLoss(ac, Params(ac), Sequences(2, 7));
}

// The gradient through time on `batch` against finite differences for
// every block: the trunk's `blocks` (the cell, after any convolutions,
// ending where the head starts), then the head's layers (reading [x ; h'],
// `in` + kH wide), log_std and the value net's layers, which must end where
// ac's layout does.
void ExpectGradientMatchesForEveryBlock(const ActorCritic& ac, const ActorCriticBatch& batch,
                                        int in, std::vector<testing::GradientBlock> blocks) {
  const int ls = ac.policy_params();
  ASSERT_EQ(testing::AddLayerBlocks("head", blocks.back().end, in + kH, {6, kA}, false, &blocks),
            ls);
  blocks.push_back({"log_std", ls, ls + kA, false});
  ASSERT_EQ(testing::AddLayerBlocks("value", ac.value_offset(), in + kH, {4, 1}, false, &blocks),
            ac.num_params());
  testing::ExpectGradientMatchesFiniteDifferences(
      ac, Params(ac), batch, {.value_coeff = 0.4, .entropy_coeff = 0.01}, blocks);
}

TEST(RecurrentActorCritic, GradientThroughTimeMatchesFiniteDifferencesForEveryBlock) {
  const int wx = 4 * kH * kN, wh = wx + 4 * kH * kH, b = wh + 4 * kH;
  // The cell learns from the policy loss only (h' is a constant in the value
  // loss): its blocks are checked against the loss without the value term.
  ExpectGradientMatchesForEveryBlock(
      ActorCritic(Shape()), Sequences(2, 7), kN,
      {{"Wx", 0, wx, true}, {"Wh", wx, wh, true}, {"b", wh, b, true}});
}

// The value loss reaches neither the cell nor the head: their gradient is
// the same bits with and without it.
TEST(RecurrentActorCritic, ValueLossLeavesThePolicyGradientAlone) {
  const ActorCritic ac(Shape());
  testing::ExpectValueLossLeavesThePolicyGradientAlone(ac, Params(ac), Sequences(2, 5));
}

// No gradient crosses an episode end: a sequence with an episode end in it
// is, in loss and gradient, the two sequences either side of the end (the
// second from state 0).
TEST(RecurrentActorCritic, AnEpisodeEndIsAsTwoSequences) {
  const ActorCritic ac(Shape());
  testing::ExpectAnEpisodeEndIsAsTwoSequences(ac, Params(ac), Sequences(1, 6), 3);
}

}  // namespace
}  // namespace strider::common

namespace strider::common {
namespace {

TEST(ConvRecurrentActorCritic, LayoutPutsTheConvolutionsBeforeTheCell) {
  const ActorCritic ac(ConvLstmShape());
  const int conv = (3 * 2 * 3 + 3) + (2 * 3 * 2 + 2);
  const int cell = 4 * kH * (kF + kH + 1);
  const int head = (6 * (kConvIn + kH) + 6) + (kA * 6 + kA);  // the head reads [x ; h']
  EXPECT_EQ(ac.policy_params(), conv + cell + head);
  const auto p = ac.InitParams(1);
  const int b = conv + 4 * kH * (kF + kH);
  for (int k = 0; k < 4 * kH; ++k) {
    EXPECT_EQ(p[static_cast<size_t>(b + k)], k >= kH && k < 2 * kH ? 1.0f : 0.0f) << k;
  }
  EXPECT_EQ(p[18], 0.0f);  // the first convolution's first bias
}

// The mean network is the ES LSTM policy with the same convolutions and
// units (float, DetTanh) over a few steps with the state carried.
TEST(ConvRecurrentActorCritic, MeanIsTheEsLstmPolicyOfTheSameKeys) {
  const ActorCriticShape s = ConvLstmShape();
  const ActorCritic ac(s);
  const std::vector<double> p = Params(ac);
  const LstmPolicy es(LstmShape{.input = kConvIn,
                                .cell = kH,
                                .head_hidden = s.policy_hidden,
                                .output = kA,
                                .conv = s.conv,
                                .hidden_unit = s.hidden_unit,
                                .output_unit = s.mean_unit});
  ASSERT_EQ(es.num_params(), ac.policy_params());
  ASSERT_EQ(ac.state_size(), kH);
  ASSERT_EQ(es.state_size(), 2 * kH);  // [h | c]
  testing::ExpectMeanIsTheEsPolicy(
      ac, es, p, 8, [](int t) { return Random(1, kConvIn, 30 + static_cast<uint64_t>(t), 1.5); },
      [](const LstmState& state, const std::vector<float>& es_state) {
        for (int k = 0; k < kH; ++k)
          EXPECT_NEAR(state.h(0, k), es_state[static_cast<size_t>(k)], 1e-5);
      });
}

TEST(ConvRecurrentActorCritic, GradientThroughTimeMatchesFiniteDifferencesForEveryBlock) {
  const int cw1 = 3 * 2 * 3, cb1 = cw1 + 3, cw2 = cb1 + 2 * 3 * 2, cb2 = cw2 + 2;
  const int wx = cb2 + 4 * kH * kF, wh = wx + 4 * kH * kH, b = wh + 4 * kH;
  // The convolutions and the cell learn from the policy loss only.
  ExpectGradientMatchesForEveryBlock(ActorCritic(ConvLstmShape()), Sequences(2, 7, kConvIn),
                                     kConvIn,
                                     {{"conv W1", 0, cw1, true},
                                      {"conv b1", cw1, cb1, true},
                                      {"conv W2", cb1, cw2, true},
                                      {"conv b2", cw2, cb2, true},
                                      {"Wx", cb2, wx, true},
                                      {"Wh", wx, wh, true},
                                      {"b", wh, b, true}});
}

// Step by step (state reset after an episode end) gives the values the loss
// computes on the same sequences, with the convolutions run row by row.
TEST(ConvRecurrentActorCritic, StepwiseForwardIsTheLossForward) {
  const ActorCritic ac(ConvLstmShape());
  testing::ExpectStepwiseValueLossIsTheLoss(ac, Params(ac), Sequences(2, 6, kConvIn));
}

}  // namespace
}  // namespace strider::common
