// An A3C learner's rollouts: n steps of the walker with the actor-critic's
// Gaussian policy (episodes continue across rollouts), then GAE advantages
// and the gradient of the A2C loss on those steps. Observations are
// normalised with the learner's own running statistics (sharing them through
// the server is still to come). Owned by one thread: it owns its walker.
#pragma once

#include <cstdint>
#include <vector>

#include "common/actor_critic.h"
#include "common/advantages.h"
#include "common/noise.h"
#include "common/normalizer.h"
#include "env/walker.h"

namespace strider::worker {

struct A3cOptions {
  std::vector<int> hidden = {64, 64};  // policy and value networks alike
  int n_steps = 8;                     // steps per rollout (one gradient push)
  common::AdvantageOptions advantages{.gamma = 0.99, .lambda = 0.9};
  common::ActorCriticLossOptions loss{.value_coeff = 0.4, .entropy_coeff = 0.0};
  double reward_scale = 0.1;  // rewards are multiplied by this for the returns
  bool normalize_advantages = true;
  bool hardcore = false;
  uint64_t seed = 1;  // episodes' environment seeds and the action noise
};

struct RolloutResult {
  std::vector<double> gradient;
  common::ActorCriticLoss loss;
  int steps = 0;
  std::vector<double> finished_returns;  // true (unscaled) returns of episodes that ended
  std::vector<int> finished_lengths;     // and their lengths in steps
};

class A3cLearner {
 public:
  A3cLearner(const A3cOptions& options, uint64_t learner_index);
  const common::ActorCritic& model() const { return model_; }
  RolloutResult Rollout(const std::vector<double>& params);
  // The true return of one episode of the policy's mean action (no noise) on
  // `env_seed`, with this learner's current observation normaliser.
  double EvaluateDeterministic(const std::vector<double>& params, uint64_t env_seed) const;

 private:
  void StartEpisode();
  Eigen::RowVectorXd Normalized(const env::Observation& obs) const;

  A3cOptions options_;
  uint64_t index_;
  common::ActorCritic model_;
  env::BipedalWalker walker_;
  common::NoiseSource noise_;
  common::ObsStats stats_;
  common::ObsNormalizer normalizer_;
  env::Observation obs_{};
  uint64_t episodes_ = 0, steps_ = 0;
  double episode_return_ = 0;
  int episode_length_ = 0;
};

}  // namespace strider::worker
