// The configuration of an A3C run: every field with its default and meaning.
// The defaults follow RL Zoo's tuned A2C for BipedalWalker-v3 (updates of
// 16 environments x 8 steps, GAE lambda 0.9, gamma 0.99, RMSProp from 9.6e-4
// decayed linearly to 0, clip 0.5, value coefficient 0.4, no entropy bonus,
// observation and reward normalisation): here each asynchronous learner's
// push is one such update. With 2 learners they train BipedalWalker-v3 to a
// 100-episode mean above 320 in 10M steps (README, "A3C"). Parsed once at the
// edge (TOML plus flags, app/), validated by ValidateA3cConfig.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"
#include "config/es_config.h"
#include "config/size_limits.h"
#include "env/terrain.h"

namespace strider::config {

// The policy network's keys (history, policy, lstm_size, hidden, gate_hidden,
// conv, conv_kernels, activation, mean_output, obs_transform) are its
// common::PolicySpec, with their meanings there; here they shape the policy
// mean (or the LSTM's head, or each mixture expert's), and `hidden` and
// `activation` the value network too (common/actor_critic.h). A mixture is
// ES's (common/mixture_mean.h), e.g. to go on training a `strider mix` or ES
// mixture walker. The defaults are ES's but for hidden, [64, 64] (RL Zoo's).
struct A3cConfig : common::PolicySpec {
  A3cConfig() { hidden = {64, 64}; }
  // --- Environment ---
  bool hardcore = false;          // BipedalWalkerHardcore-v3 instead of BipedalWalker-v3
  double initial_log_std = -0.5;  // the policy's standard deviation starts at exp(this)
  // Curriculum over the hardcore terrain's difficulty, for training episodes
  // only (the server's evaluations always run the true task): an episode a
  // learner starts after s env steps of its own (all its walkers together)
  // runs at difficulty curriculum_start + (1 - curriculum_start) * s /
  // curriculum_steps, 1 from s = curriculum_steps on. Per learner, so that a
  // learner's episodes do not depend on the others' timing: with L learners
  // the run has taken about L * s steps (config/curriculum.h, env/terrain.h).
  double curriculum_start = 1.0;  // difficulty at step 0, in [0, 1]; 1 = no curriculum
  uint64_t curriculum_steps = 0;  // each learner's env steps of the ramp to 1; 0 = none
  // Obstacle kinds of the training episodes (env::kStumpBit | kStairsBit | kPitBit;
  // TOML: a list of "stump", "stairs", "pit"); evaluations have all three.
  uint32_t obstacles = env::kAllObstacles;
  // --- Rollouts (each learner) ---
  uint64_t seed = 1;           // run seed: initial parameters, environment seeds, action noise
  int envs_per_learner = 16;   // environments a learner steps side by side
  int n_steps = 8;             // steps per environment per rollout (one push)
  double gamma = 0.99;         // discount
  double gae_lambda = 0.9;     // GAE; 1 = n-step returns
  double value_coeff = 0.4;    // weight of the value loss
  double entropy_coeff = 0.0;  // weight of the entropy bonus
  bool normalize_advantages = false;
  // Rewards divided by the running standard deviation of each environment's
  // discounted return (VecNormalize's scheme), then clipped to +-reward_clip.
  bool normalize_rewards = true;
  double reward_clip = 10.0;
  // The env's reward clipped to +-this before anything else, 0 = off. The
  // published A3C hardcore walker (dgriff777/a3c_continuous at e47c8e0,
  // player_util.py) trained on rewards clipped to +-1: a fall then costs 1,
  // not 100, no more than a few steps of walking, so standing before an
  // obstacle is no longer the safe choice. Evaluations use the true reward.
  double env_reward_clip = 0;
  // --- Parameter server ---
  double learning_rate = 9.6e-4;  // RMSProp step size at the start
  bool lr_decay = true;           // linearly to 0 at total_steps
  double rmsprop_rho = 0.99;
  double rmsprop_epsilon = 1e-5;
  double max_grad_norm = 0.5;            // each push clipped to this L2 norm (0 = off)
  int max_staleness = 8;                 // pushes computed on older parameters are dropped
  bool stale_inverse_weighting = false;  // else applied with weight 1
  // The run's first env steps (all learners together) in which only the value
  // network learns: the server zeroes each push's policy part (the mean
  // network and log_std) before applying it, so that a warm-started policy
  // meets a critic that has learned its returns before the policy gradient,
  // whose advantages that critic makes, moves it. 0 = none.
  uint64_t value_warmup_steps = 0;
  // --- Run length, evaluation, run folder ---
  uint64_t total_steps = 10'000'000;    // env steps of training, then the run ends
  uint64_t eval_every_steps = 250'000;  // evaluate the noise-free policy this often (0 = never)
  int eval_episodes = 16;               // held-out episodes per evaluation
  int checkpoint_every_s = 60;          // seconds between checkpoints (and on SIGINT/SIGTERM)
  int heartbeat_ms = 1000;              // heartbeat interval; a peer silent for 3 is dead
};

// Each key in its range (config/a3c_settings.h), then their consistency;
// the error names the field and the fix.
Status ValidateA3cConfig(const A3cConfig& c);

}  // namespace strider::config
