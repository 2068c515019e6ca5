// An A3C learner's rollouts: `envs_per_learner` walkers stepped side by side
// for n steps with the actor-critic's Gaussian policy (episodes continue
// across rollouts), then GAE advantages and the gradient of the A2C loss on
// all those steps: one push's worth. Observations go through the config's
// input transform when the policy uses them (common/obs_transform.h, the
// function the ES policy runner applies: the normaliser the parameter server
// publishes (SetNormalizer), or clip_scale), and the last `history`
// transformed ones are stacked as its input (common::ObservationHistory, as
// ES does: restarted at each episode's reset observation); the raw observations seen are summed for
// the server to merge (TakeObsStats). Rewards are scaled by the running standard deviation of each
// environment's discounted return (VecNormalize's scheme), kept by the learner itself.
//
// Recurrent policies (an LSTM, or a mixture's two experts; common/actor_critic.h):
// each environment's LSTM state is carried across the rollouts of one
// episode and reset to 0 at its start; a rollout's gradient goes back
// through its own steps only (its initial states are constants), and the
// value at its end bootstraps from the state after its last step.
//
// Determinism: the action noise is counter-based on (learner index, step),
// environment seeds follow (run seed, learner index, episode), and so does
// the terrain curriculum (the learner's own steps): the same parameters and
// normaliser give the same rollout, bit for bit.
//
// Owned by one thread: it owns its walkers.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/actor_critic.h"
#include "common/noise.h"
#include "common/normalizer.h"
#include "common/obs_history.h"
#include "config/a3c_config.h"
#include "env/walker.h"

namespace strider::worker {

struct RolloutResult {
  std::vector<double> gradient;
  common::ActorCriticLoss loss;
  int steps = 0;
  std::vector<double> finished_returns;  // true (unscaled) returns of episodes that ended
  std::vector<int> finished_lengths;     // and their lengths in steps
  // What the gradient was computed on (rows e * n_steps + t: environment e's
  // step t), for tests and diagnostics.
  common::ActorCriticBatch batch;
};

class A3cLearner {
 public:
  A3cLearner(const config::A3cConfig& config, uint64_t learner_index);
  ~A3cLearner();
  const common::ActorCritic& model() const { return model_; }
  uint64_t index() const { return index_; }

  RolloutResult Rollout(const std::vector<double>& params);
  // The normaliser to apply from now on (the server's, published with the
  // parameters). Sizes are 24 (validated by the caller).
  void SetNormalizer(std::vector<float> mean, std::vector<float> std);
  // Sums of the raw observations seen since the last call.
  common::ObsStats TakeObsStats();

  // The true return of one episode of the policy's mean action (no noise) on
  // `env_seed`, with the current normaliser (and the LSTM state carried
  // through the episode). `actions`, if non-null, receives every step's.
  double EvaluateDeterministic(const std::vector<double>& params, uint64_t env_seed,
                               std::vector<env::Action>* actions = nullptr) const;

 private:
  struct Env;
  void StartEpisode(Env& e);
  // The config's input transform of one raw observation (24 floats).
  void Transform(const float* obs, float* out) const;
  // The reward trained on: clipped to +-env_reward_clip, then (with
  // normalize_rewards) scaled by the return's running std and clipped.
  double ScaleReward(Env& e, double reward);

  config::A3cConfig config_;
  uint64_t index_;
  common::ActorCritic model_;
  std::vector<std::unique_ptr<Env>> envs_;
  common::NoiseSource noise_;
  common::ObsStats stats_;
  common::ObsNormalizer normalizer_;
  // Row k: environment k's (E x model_.state_size(): H, 2H for a mixture
  // [A | B], 0 for the MLP).
  common::LstmState state_;
  uint64_t episodes_ = 0, steps_ = 0;
  // Running variance of the discounted returns (parallel Welford), for the
  // reward scaling; starts at mean 0, variance 1, count 1e-4 like VecNormalize.
  double ret_mean_ = 0, ret_var_ = 1, ret_count_ = 1e-4;
};

}  // namespace strider::worker
