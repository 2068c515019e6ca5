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

// The policy's keys (common::PolicySpec), as both algorithms' configs hold them.
inline Status ValidatePolicySpec(const common::PolicySpec& p) {
  using common::Activation, common::MeanOutput, common::ObsTransform, common::PolicyKind;
  auto bad = [](const std::string& what) { return Status::InvalidArgument("config: " + what); };
  if (p.history < 1 || p.history > 64) return bad("history must be in [1, 64]");
  if (p.policy != PolicyKind::kMlp && p.policy != PolicyKind::kLstm &&
      p.policy != PolicyKind::kMixture)
    return bad(std::string("policy must be ") + common::kPolicyKindChoices);
  if (p.lstm_size < 1 || p.lstm_size > 1024) return bad("lstm_size must be in [1, 1024]");
  if (p.gate_hidden < 1 || p.gate_hidden > 1024) return bad("gate_hidden must be in [1, 1024]");
  if (p.conv.size() > 8) return bad("conv must list at most 8 layers' channels (empty = none)");
  if (p.conv.size() != p.conv_kernels.size())
    return bad("conv_kernels must give one kernel width per conv layer (conv has " +
               std::to_string(p.conv.size()) + ", conv_kernels " +
               std::to_string(p.conv_kernels.size()) + ")");
  for (int c : p.conv)
    if (c < 1 || c > 1024) return bad("each conv layer's channels must be in [1, 1024]");
  for (int k : p.conv_kernels)
    if (k < 1 || k > 24)
      return bad("each conv kernel width must be in [1, 24] (a frame's features)");
  if (!p.conv.empty() && p.policy != PolicyKind::kLstm)
    return bad("conv needs policy = \"lstm\" (the convolutions feed the LSTM cell)");
  if (p.activation != Activation::kTanh && p.activation != Activation::kLeakyRelu)
    return bad(std::string("activation must be ") + common::kActivationChoices);
  if (p.mean_output != MeanOutput::kTanh && p.mean_output != MeanOutput::kSoftsign)
    return bad(std::string("mean_output must be ") + common::kMeanOutputChoices);
  if (p.obs_transform != ObsTransform::kNormalize && p.obs_transform != ObsTransform::kClipScale)
    return bad(std::string("obs_transform must be ") + common::kObsTransformChoices);
  if (p.policy == PolicyKind::kMixture &&
      (p.activation != Activation::kTanh || p.mean_output != MeanOutput::kTanh ||
       p.obs_transform != ObsTransform::kNormalize))
    return bad(
        "activation, mean_output and obs_transform are for policy = \"mlp\" or \"lstm\": a "
        "mixture's experts and gate are tanh networks on the normalised input; leave them at "
        "their defaults");
  if (p.hidden.empty() || p.hidden.size() > 8) return bad("hidden must list 1 to 8 layer sizes");
  for (int h : p.hidden)
    if (h < 1 || h > 4096) return bad("each hidden layer size must be in [1, 4096]");
  return Status::Ok();
}

// The terrain-curriculum keys both algorithms' configs share; `ramp_key`
// names the ramp's length (generations for ES, steps for A3C), `has_ramp`
// whether it is set; `prefix` is put before the start's and the obstacles'
// key names ("mix_": ES's mix course).
inline Status ValidateCurriculumKeys(bool hardcore, double start, bool has_ramp,
                                     const char* ramp_key, uint32_t obstacles,
                                     const std::string& prefix = "") {
  auto bad = [](const std::string& what) { return Status::InvalidArgument("config: " + what); };
  const std::string start_key = prefix + "curriculum_start", obstacles_key = prefix + "obstacles";
  if (!(start >= 0 && start <= 1)) return bad(start_key + " must be in [0, 1] (1 = no curriculum)");
  if (start < 1 && !has_ramp)
    return bad(start_key + " < 1 needs " + ramp_key + " > 0, the ramp's length");
  if (obstacles == 0 || (obstacles & ~env::kAllObstacles) != 0)
    return bad(obstacles_key + " must list one or more of \"stump\", \"stairs\", \"pit\"");
  if (!hardcore && (start < 1 || obstacles != env::kAllObstacles))
    return bad(start_key + " and " + obstacles_key +
               " apply to hardcore terrain only; set hardcore = true");
  return Status::Ok();
}

// Checks ranges and consistency; the error names the field and the fix.
inline Status ValidateEsConfig(const EsConfig& c) {
  auto bad = [](const std::string& what) { return Status::InvalidArgument("config: " + what); };
  if (Status s = ValidatePolicySpec(c); !s.ok()) return s;
  if (c.max_episode_steps < 0 || c.max_episode_steps > 100000)
    return bad("max_episode_steps must be in [0, 100000] (0 = the registered limit)");
  if (c.curriculum_generations < 0) return bad("curriculum_generations must be >= 0 (0 = none)");
  if (c.stall_steps != 0 && (c.stall_steps < 10 || c.stall_steps > 100000))
    return bad("stall_steps must be 0 (never) or in [10, 100000]");
  if (!(c.stall_penalty >= 0 && c.stall_penalty <= 1000))
    return bad("stall_penalty must be in [0, 1000]");
  if (c.stall_penalty != 0 && c.stall_steps == 0)
    return bad("stall_penalty needs stall_steps > 0 (the steps after which a walker has stalled)");
  if (Status s =
          ValidateCurriculumKeys(c.hardcore, c.curriculum_start, c.curriculum_generations > 0,
                                 "curriculum_generations", c.obstacles);
      !s.ok())
    return s;
  if (!(c.mix_share >= 0 && c.mix_share <= 1))
    return bad("mix_share must be in [0, 1] (0 = no second course)");
  if (c.mix_share > 0) {
    if (Status s =
            ValidateCurriculumKeys(c.hardcore, c.mix_curriculum_start, c.curriculum_generations > 0,
                                   "curriculum_generations", c.mix_obstacles, "mix_");
        !s.ok())
      return s;
  } else if (c.mix_curriculum_start != 1.0 || c.mix_obstacles != env::kAllObstacles ||
             c.mix_fall_penalty.has_value()) {
    return bad("mix_obstacles, mix_curriculum_start and mix_fall_penalty need mix_share > 0");
  }
  if (c.population < 2 || c.population % 2 != 0 || c.population > 1000000)
    return bad("population must be even and in [2, 1000000] (antithetic pairs)");
  if (c.episodes_per_candidate < 1 || c.episodes_per_candidate > 1024)
    return bad("episodes_per_candidate must be in [1, 1024] (1 = one terrain per candidate)");
  if (static_cast<int64_t>(c.population) / 2 * c.episodes_per_candidate > 1000000)
    return bad("population / 2 * episodes_per_candidate must be at most 1000000 episode pairs");
  if (c.pairs_per_unit < 1 || c.pairs_per_unit > 1024)
    return bad("pairs_per_unit must be in [1, 1024]");
  if (!(c.sigma > 0 && c.sigma < 10)) return bad("sigma must be in (0, 10)");
  if (!(c.step_size > 0 && c.step_size < 10)) return bad("step_size must be in (0, 10)");
  if (!(c.l2_coeff >= 0 && c.l2_coeff < 10)) return bad("l2_coeff must be in [0, 10)");
  if (c.generations < 0) return bad("generations must be >= 0");
  if (c.eval_every < 0) return bad("eval_every must be >= 0 (0 = never)");
  if (c.eval_episodes < 1 || c.eval_episodes > 100000)
    return bad("eval_episodes must be in [1, 100000]");
  if (c.checkpoint_every < 1) return bad("checkpoint_every must be >= 1");
  if (c.lease_ms < 100) return bad("lease_ms must be >= 100");
  if (c.heartbeat_ms < 10 || c.heartbeat_ms > 60000)
    return bad("heartbeat_ms must be in [10, 60000]");
  if (!(c.verify >= 0 && c.verify <= 1))
    return bad("verify must be in [0, 1] (the share of units computed twice)");
  return CheckEsSizes(c);  // the network against the message and checkpoint limits
}

}  // namespace strider::config
