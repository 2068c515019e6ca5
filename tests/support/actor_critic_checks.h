// Checks every recurrent actor-critic's tests make (the LSTM's, the
// convolutional LSTM's, the mixture's: tests/common/recurrent_actor_critic_test.cc,
// tests/common/mixture_actor_critic_test.cc), written once: fixed pseudo-random
// matrices and sequences, the mean against the ES policy step by step, the
// gradient through time block by block, the value loss replayed step by step,
// the value loss's reach, and an episode end as a cut between two sequences.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/actor_critic.h"
#include "common/noise.h"
#include "tests/support/finite_difference.h"

namespace strider::testing {

// rows x cols of `scale` times standard normals, fixed by (seed, index).
inline Eigen::MatrixXd RandomMatrix(int rows, int cols, uint64_t seed, uint64_t index,
                                    double scale) {
  std::vector<float> v(static_cast<size_t>(rows * cols));
  common::NoiseSource(seed).Fill(1, index, v.data(), v.size());
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = scale * v[static_cast<size_t>(r * cols + c)];
  return m;
}

// `envs` sequences of `steps` steps of `inputs` observations (scaled by
// obs_scale), `actions` actions and a recurrent state of `state` floats;
// environment 0's episode ends at step 2, 1's at 4.
inline common::ActorCriticBatch RandomSequences(uint64_t seed, int envs, int steps, int inputs,
                                                int actions, int state, double obs_scale) {
  common::ActorCriticBatch b;
  const int rows = envs * steps;
  b.obs = RandomMatrix(rows, inputs, seed, 0, obs_scale);
  b.actions = RandomMatrix(rows, actions, seed, 1, 0.8);
  b.advantages = RandomMatrix(rows, 1, seed, 2, 2.0).col(0);
  b.returns = RandomMatrix(rows, 1, seed, 3, 3.0).col(0);
  b.steps = steps;
  b.ends.assign(static_cast<size_t>(rows), false);
  b.ends[2] = true;
  if (envs > 1) b.ends[static_cast<size_t>(steps + 4)] = true;
  b.initial = {RandomMatrix(envs, state, seed, 4, 0.5), RandomMatrix(envs, state, seed, 5, 0.5)};
  return b;
}

// Over `steps` steps from a zero state, carried, of inputs input(t) (1 x n
// each): the actor-critic's mean is es.Step's action (the ES float policy of
// the same keys, parameters p's first policy_params()) to 1e-5, and
// check_state(state, es_state) holds after each step; the means are not all
// near 0.
template <typename EsPolicy, typename Input, typename CheckState>
void ExpectMeanIsTheEsPolicy(const common::ActorCritic& ac, const EsPolicy& es,
                             const std::vector<double>& p, int steps, const Input& input,
                             const CheckState& check_state) {
  const std::vector<float> pf(p.begin(), p.begin() + ac.policy_params());
  common::LstmState state = common::LstmState::Zero(1, ac.state_size());
  const int actions = ac.shape().action_dim;
  std::vector<float> es_state(static_cast<size_t>(es.state_size()), 0.0f),
      action(static_cast<size_t>(actions));
  Eigen::MatrixXd mean;
  double largest = 0;
  for (int t = 0; t < steps; ++t) {
    const Eigen::MatrixXd x = input(t);
    std::vector<float> xf(static_cast<size_t>(x.cols()));
    for (int k = 0; k < x.cols(); ++k) xf[static_cast<size_t>(k)] = static_cast<float>(x(0, k));
    ac.Step(p, x, &state, &mean, nullptr);
    es.Step(pf.data(), xf.data(), es_state.data(), action.data());
    for (int k = 0; k < actions; ++k) {
      EXPECT_NEAR(mean(0, k), action[static_cast<size_t>(k)], 1e-5) << t << " " << k;
      largest = std::max(largest, std::abs(mean(0, k)));
    }
    check_state(state, es_state);
  }
  EXPECT_GT(largest, 0.05);  // the means were not all near 0
}

// A block [begin, end) of the parameter vector whose gradient is checked;
// `policy_loss_only` where only the policy loss reaches it (a recurrent trunk
// or a mixture's mean network, to which h' is a constant in the value loss):
// checked against the loss without its value term.
struct GradientBlock {
  std::string name;
  int begin, end;
  bool policy_loss_only;
};

// The blocks of an MLP's layers stored from parameter `begin`, each layer's
// weights (out x in) then its biases: "<name> W1", "<name> b1", "<name> W2",
// ... for `inputs` inputs and layers of `widths` outputs; where they end.
inline int AddLayerBlocks(const std::string& name, int begin, int inputs,
                          const std::vector<int>& widths, bool policy_loss_only,
                          std::vector<GradientBlock>* blocks) {
  int at = begin, in = inputs;
  for (size_t l = 0; l < widths.size(); ++l) {
    const int out = widths[l], w_end = at + out * in, b_end = w_end + out;
    const std::string layer = std::to_string(l + 1);
    blocks->push_back({name + " W" + layer, at, w_end, policy_loss_only});
    blocks->push_back({name + " b" + layer, w_end, b_end, policy_loss_only});
    at = b_end;
    in = out;
  }
  return at;
}

// LossAndGradient's gradient (options `o`) on `batch` against central
// finite differences of step `h` (CompareWithFiniteDifferences'), block by
// block: each block to 1e-6 of its largest entry, and each with a gradient
// to check. The largest relative error.
inline double ExpectGradientMatchesFiniteDifferences(const common::ActorCritic& ac,
                                                     const std::vector<double>& p,
                                                     const common::ActorCriticBatch& batch,
                                                     const common::ActorCriticLossOptions& o,
                                                     const std::vector<GradientBlock>& blocks,
                                                     double h = 1e-6) {
  std::vector<double> grad;
  ac.LossAndGradient(p, batch, o, &grad);
  auto objective = [&](const std::vector<double>& q, bool policy_loss_only) {
    std::vector<double> unused;
    const common::ActorCriticLoss l = ac.LossAndGradient(q, batch, o, &unused);
    return policy_loss_only ? l.total - o.value_coeff * l.value : l.total;
  };
  double worst = 0;
  for (const GradientBlock& blk : blocks) {
    const BlockError e = CompareWithFiniteDifferences(
        p, grad, blk.begin, blk.end,
        [&](const std::vector<double>& q) { return objective(q, blk.policy_loss_only); }, h);
    EXPECT_LT(e.worst, 1e-6) << blk.name << " (largest entry " << e.scale << ")";
    EXPECT_GT(e.scale, 1e-6) << blk.name << " has no gradient to check";
    worst = std::max(worst, e.worst);
  }
  return worst;
}

// Step by step (the state reset after an episode end, as the learner does),
// the value loss must be what LossAndGradient computes on the same sequences.
inline void ExpectStepwiseValueLossIsTheLoss(const common::ActorCritic& ac,
                                             const std::vector<double>& p,
                                             const common::ActorCriticBatch& b) {
  const int envs = static_cast<int>(b.initial.h.rows()), steps = b.steps;
  common::LstmState s = b.initial;
  Eigen::MatrixXd mean, x(envs, b.obs.cols());
  Eigen::VectorXd value;
  double sq = 0;
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < envs; ++e) x.row(e) = b.obs.row(e * steps + t);
    ac.Step(p, x, &s, &mean, &value);
    for (int e = 0; e < envs; ++e) {
      const double err = value(e) - b.returns(e * steps + t);
      sq += err * err;
      if (b.ends[static_cast<size_t>(e * steps + t)]) {
        s.h.row(e).setZero();
        s.c.row(e).setZero();
      }
    }
  }
  std::vector<double> grad;
  EXPECT_NEAR(ac.LossAndGradient(p, b, {}, &grad).value, sq / (envs * steps), 1e-12);
}

// The value loss reaches no parameter of the mean network: their gradient is
// the same bits with and without it, and the value net's is not.
inline void ExpectValueLossLeavesThePolicyGradientAlone(const common::ActorCritic& ac,
                                                        const std::vector<double>& p,
                                                        const common::ActorCriticBatch& batch) {
  std::vector<double> with, without;
  ac.LossAndGradient(p, batch, {.value_coeff = 0.4}, &with);
  ac.LossAndGradient(p, batch, {.value_coeff = 0.0}, &without);
  const int n = ac.policy_params();
  EXPECT_EQ(std::vector<double>(with.begin(), with.begin() + n),
            std::vector<double>(without.begin(), without.begin() + n));
  EXPECT_NE(with, without);  // the value net's own gradient
}

// No gradient crosses an episode end: `one` (a single sequence) with its
// episode ending at step cut - 1 is, in loss and gradient, the two sequences
// of `cut` steps either side of the end, the second from state 0.
inline void ExpectAnEpisodeEndIsAsTwoSequences(const common::ActorCritic& ac,
                                               const std::vector<double>& p,
                                               common::ActorCriticBatch one, int cut) {
  const int steps = one.steps;
  one.ends.assign(static_cast<size_t>(steps), false);
  one.ends[static_cast<size_t>(cut - 1)] = true;
  common::ActorCriticBatch two = one;
  two.steps = cut;
  two.initial = common::LstmState::Zero(2, static_cast<int>(one.initial.h.cols()));
  two.initial.h.row(0) = one.initial.h.row(0);
  two.initial.c.row(0) = one.initial.c.row(0);
  std::vector<double> g1, g2;
  const common::ActorCriticLoss l1 = ac.LossAndGradient(p, one, {.value_coeff = 0.4}, &g1);
  const common::ActorCriticLoss l2 = ac.LossAndGradient(p, two, {.value_coeff = 0.4}, &g2);
  EXPECT_NEAR(l1.total, l2.total, 1e-12);
  ASSERT_EQ(g1.size(), g2.size());
  for (size_t k = 0; k < g1.size(); ++k) EXPECT_NEAR(g1[k], g2[k], 1e-12) << k;
}

}  // namespace strider::testing
