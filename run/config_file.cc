#include "run/config_file.h"

#include <sstream>

#include "run/toml_keys.h"

namespace strider::run {
namespace {

using C = config::EsConfig;
namespace tk = toml_keys;

const tk::Keys<C>& Keys() {
  static const tk::Keys<C> keys = tk::WithNetworkKeys<C>({
      {"hardcore", tk::Bool(&C::hardcore)},
      {"history", tk::Int(&C::history)},
      {"max_episode_steps", tk::Int(&C::max_episode_steps)},
      {"policy", tk::Choice(&C::policy, common::ParsePolicyKind, common::kPolicyKindChoices)},
      {"hidden", tk::Layers(&C::hidden)},
      {"lstm_size", tk::Int(&C::lstm_size)},
      {"gate_hidden", tk::Int(&C::gate_hidden)},
      {"seed", tk::Int(&C::seed)},
      {"population", tk::Int(&C::population)},
      {"pairs_per_unit", tk::Int(&C::pairs_per_unit)},
      {"episodes_per_candidate", tk::Int(&C::episodes_per_candidate)},
      {"sigma", tk::Real(&C::sigma)},
      {"step_size", tk::Real(&C::step_size)},
      {"l2_coeff", tk::Real(&C::l2_coeff)},
      {"fall_penalty", tk::Bool(&C::fall_penalty)},
      {"adaptive_episode_cap", tk::Bool(&C::adaptive_episode_cap)},
      {"generations", tk::Int(&C::generations)},
      {"eval_every", tk::Int(&C::eval_every)},
      {"eval_episodes", tk::Int(&C::eval_episodes)},
      {"checkpoint_every", tk::Int(&C::checkpoint_every)},
      {"lease_ms", tk::Int(&C::lease_ms)},
      {"heartbeat_ms", tk::Int(&C::heartbeat_ms)},
      {"curriculum_start", tk::Real(&C::curriculum_start)},
      {"curriculum_generations", tk::Int(&C::curriculum_generations)},
      {"obstacles", tk::Obstacles(&C::obstacles)},
      {"mix_share", tk::Real(&C::mix_share)},
      {"mix_obstacles", tk::Obstacles(&C::mix_obstacles)},
      {"mix_curriculum_start", tk::Real(&C::mix_curriculum_start)},
      {"mix_fall_penalty", tk::OptionalBool(&C::mix_fall_penalty)},
      {"verify", tk::Real(&C::verify)},
      {"stall_steps", tk::Int(&C::stall_steps)},
      {"stall_penalty", tk::Real(&C::stall_penalty)},
  });
  return keys;
}

}  // namespace

StatusOr<config::EsConfig> LoadEsConfigFile(const std::string& path, config::EsConfig c) {
  auto text = tk::ReadConfigText(path, kMaxConfigBytes);
  if (!text.ok()) return text.status();
  return ParseEsConfig(*text, path, std::move(c));
}

StatusOr<config::EsConfig> ParseEsConfig(std::string_view text, const std::string& path,
                                         config::EsConfig c) {
  return tk::ApplyValidated(text, path, Keys(), std::move(c), kMaxConfigBytes,
                            config::ValidateEsConfig);
}

std::string EsConfigToToml(const config::EsConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# strider ES run configuration (keys: see config/es_config.h)\n";
  o << "hardcore = " << (c.hardcore ? "true" : "false") << "\n";
  o << "history = " << c.history << "\nmax_episode_steps = " << c.max_episode_steps << "\n";
  o << "policy = \"" << common::PolicyKindName(c.policy) << "\"\n";
  o << "hidden = [";
  for (size_t k = 0; k < c.hidden.size(); ++k) o << (k ? ", " : "") << c.hidden[k];
  o << "]\nlstm_size = " << c.lstm_size << "\n";
  if (c.policy == common::PolicyKind::kMixture) o << "gate_hidden = " << c.gate_hidden << "\n";
  o << "seed = " << c.seed << "\npopulation = " << c.population
    << "\npairs_per_unit = " << c.pairs_per_unit << "\nsigma = " << c.sigma
    << "\nstep_size = " << c.step_size << "\nl2_coeff = " << c.l2_coeff
    << "\nfall_penalty = " << (c.fall_penalty ? "true" : "false")
    << "\nadaptive_episode_cap = " << (c.adaptive_episode_cap ? "true" : "false")
    << "\ngenerations = " << c.generations << "\neval_every = " << c.eval_every
    << "\neval_episodes = " << c.eval_episodes << "\ncheckpoint_every = " << c.checkpoint_every
    << "\nlease_ms = " << c.lease_ms << "\nheartbeat_ms = " << c.heartbeat_ms << "\n";
  o << "curriculum_start = " << c.curriculum_start
    << "\ncurriculum_generations = " << c.curriculum_generations
    << "\nobstacles = " << tk::ObstaclesToToml(c.obstacles) << "\n";
  // Only when set, so that the files of runs without it stay as they were.
  if (c.verify != 0) o << "verify = " << c.verify << "\n";
  if (c.stall_steps != 0) o << "stall_steps = " << c.stall_steps << "\n";
  if (c.stall_penalty != 0) o << "stall_penalty = " << c.stall_penalty << "\n";
  if (c.episodes_per_candidate != 1)
    o << "episodes_per_candidate = " << c.episodes_per_candidate << "\n";
  o << tk::NetworkKeysToToml(c);
  if (c.mix_share != 0) {
    o << "mix_share = " << c.mix_share
      << "\nmix_obstacles = " << tk::ObstaclesToToml(c.mix_obstacles)
      << "\nmix_curriculum_start = " << c.mix_curriculum_start << "\n";
    if (c.mix_fall_penalty) {
      o << "mix_fall_penalty = " << (*c.mix_fall_penalty ? "true" : "false") << "\n";
    }
  }
  return o.str();
}

}  // namespace strider::run
