// Checks every recurrent actor-critic's tests make (the LSTM's, the
// convolutional LSTM's, the mixture's: tests/common/recurrent_actor_critic_test.cc,
// tests/common/mixture_actor_critic_test.cc), written once: fixed pseudo-random
// matrices and sequences, the value loss replayed step by step, the value
// loss's reach, and an episode end as a cut between two sequences.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/actor_critic.h"
#include "common/noise.h"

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
