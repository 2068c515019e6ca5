// The configuration of an ES run: every field with its default and meaning.
// The defaults train BipedalWalker-v3 to a mean return above 300 over 100
// held-out episodes in about 100 generations (README, "A trained walker").
// Parsed once at the edge (a TOML file plus command-line overrides, app/),
// validated by ValidateEsConfig, then passed down; libraries never read files
// or environment variables themselves.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
#include "common/obs_transform.h"
#include "common/policy_spec.h"
#include "common/units.h"
#include "config/size_limits.h"
#include "env/terrain.h"

namespace strider::config {

// The policy network's keys (history, policy, hidden, lstm_size, gate_hidden,
// conv, conv_kernels, activation, mean_output, obs_transform) are its
// common::PolicySpec, with their defaults and meanings there: an ES run's
// config is its policy's spec plus the settings below.
struct EsConfig : common::PolicySpec {
  // --- Environment ---
  bool hardcore = false;      // BipedalWalkerHardcore-v3 instead of BipedalWalker-v3
  int max_episode_steps = 0;  // TimeLimit; 0 = the registered 1600 / 2000
  // Curriculum over the hardcore terrain's difficulty, for training episodes
  // only (validation always runs the true task): generation g's episodes run
  // at difficulty curriculum_start + (1 - curriculum_start) * g /
  // curriculum_generations, 1 from g = curriculum_generations on
  // (config/curriculum.h; what a difficulty does: env/terrain.h).
  double curriculum_start = 1.0;   // difficulty at generation 0, in [0, 1]; 1 = no curriculum
  int curriculum_generations = 0;  // length of the ramp to 1; 0 = no curriculum
  // Obstacle kinds of the training episodes (env::kStumpBit | kStairsBit | kPitBit;
  // TOML: a list of "stump", "stairs", "pit"); validation has all three.
  uint32_t obstacles = env::kAllObstacles;
  // A second training course for a share of the antithetic pairs (both
  // members of a pair always share one course): mix_share of them, picked by a
  // hash of the pair's environment seed, run on mix_obstacles only, at a
  // difficulty ramped from mix_curriculum_start to 1 over
  // curriculum_generations (config/curriculum.h). So a run can train on the
  // true terrain and on, say, stump-only courses at once, learning one
  // obstacle without forgetting the others. 0 = none.
  double mix_share = 0;
  uint32_t mix_obstacles = env::kAllObstacles;
  double mix_curriculum_start = 1.0;
  // The fall penalty on the mix course's pairs (unset: fall_penalty's, as
  // on the main course). false with fall_penalty true: trying an obstacle on
  // the mix course costs no more than standing before it, while the main
  // course keeps the true reward. Training only, as fall_penalty.
  std::optional<bool> mix_fall_penalty = std::nullopt;

  // --- Evolution Strategies ---
  uint64_t seed = 1;     // run seed: noise, environment seeds, initial parameters
  int population = 128;  // episodes per generation: population/2 antithetic pairs
  // Robust fitness: every perturbation is scored by its mean return over this
  // many training terrains, both members of an antithetic pair on the same
  // ones, drawn from (seed, generation, pair, terrain) (common/es_seeds.h);
  // ranks are over the means. A generation runs population *
  // episodes_per_candidate episodes.
  int episodes_per_candidate = 1;
  // Episode pairs (one antithetic pair on one terrain) in one work unit
  // (fixed, so results never depend on workers). A generation has
  // population / 2 * episodes_per_candidate of them, so units stay small
  // however many terrains a candidate is scored on.
  int pairs_per_unit = 2;
  double sigma = 0.05;      // noise standard deviation
  double step_size = 0.02;  // Adam step size
  double l2_coeff = 0.005;  // L2 weight decay coefficient
  // false: during training only, the -100 fall penalty counts as 0 (estool's
  // trick); evaluation always uses the true reward.
  bool fall_penalty = false;
  // Cut training episodes at twice the previous generation's mean length
  // (OpenAI-ES); evaluation episodes always run to the time limit.
  bool adaptive_episode_cap = true;
  // Training episodes only: end one when the hull has not got 1 m further than
  // its furthest point for this many steps (a walker standing before an
  // obstacle until the time limit teaches nothing more); its return is what it
  // had earned, with no penalty. 0 = never; evaluation episodes never end so.
  int stall_steps = 0;
  // Subtracted from the return of a training episode that stall_steps ended
  // (training-time shaping: with 100, standing before an obstacle counts as a
  // fall, so that trying it is no worse than waiting). 0 = none.
  double stall_penalty = 0;
  int generations = 150;  // generations to run (the run stops after this many)

  // --- Evaluation of the noise-free policy on held-out seeds ---
  int eval_every = 10;     // every K generations (0 = never)
  int eval_episodes = 16;  // episodes per evaluation

  // --- Run folder and cluster ---
  int checkpoint_every = 10;  // generations between checkpoints (and on SIGINT/SIGTERM)
  int lease_ms = 15000;       // a unit not returned by then goes to another worker
  int heartbeat_ms = 1000;    // heartbeat interval; a peer silent for 3 is dead
  // Share of units (0 to 1) also computed by a second, different worker and
  // compared bit for bit; a mismatch is settled by the coordinator computing
  // the unit itself, and the worker that lied gets no more work (docs/cluster.md).
  double verify = 0;
};

// The policy's keys (common::PolicySpec), as both algorithms' configs hold
// them: each in its range (config/policy_settings.h), and consistent.
Status ValidatePolicySpec(const common::PolicySpec& p);
// Their consistency alone (the ranges are checked with the config's table).
Status CheckPolicyConsistency(const common::PolicySpec& p);

// The terrain-curriculum keys both algorithms' configs share (their ranges
// are in the tables); `ramp_key` names the ramp's length (generations for
// ES, steps for A3C), `has_ramp` whether it is set; `prefix` is put before
// the start's and the obstacles' key names ("mix_": ES's mix course).
Status ValidateCurriculumKeys(bool hardcore, double start, bool has_ramp, const char* ramp_key,
                              uint32_t obstacles, const std::string& prefix = "");

// Each key in its range (config/es_settings.h), then their consistency; the
// error names the field and the fix.
Status ValidateEsConfig(const EsConfig& c);

}  // namespace strider::config
