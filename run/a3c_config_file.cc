#include "run/a3c_config_file.h"

#include <sstream>

#include "run/config_file.h"
#include "run/toml_keys.h"

namespace strider::run {
namespace {

using C = config::A3cConfig;
namespace tk = toml_keys;

const tk::Keys<C>& Keys() {
  static const tk::Keys<C> keys = tk::WithNetworkKeys<C>({
      {"hardcore", tk::Bool(&C::hardcore)},
      {"history", tk::Int(&C::history)},
      {"policy", tk::Choice(&C::policy, common::ParsePolicyKind, common::kPolicyKindChoices)},
      {"lstm_size", tk::Int(&C::lstm_size)},
      {"hidden", tk::Layers(&C::hidden)},
      {"gate_hidden", tk::Int(&C::gate_hidden)},
      {"initial_log_std", tk::Real(&C::initial_log_std)},
      {"seed", tk::Int(&C::seed)},
      {"envs_per_learner", tk::Int(&C::envs_per_learner)},
      {"n_steps", tk::Int(&C::n_steps)},
      {"gamma", tk::Real(&C::gamma)},
      {"gae_lambda", tk::Real(&C::gae_lambda)},
      {"value_coeff", tk::Real(&C::value_coeff)},
      {"entropy_coeff", tk::Real(&C::entropy_coeff)},
      {"normalize_advantages", tk::Bool(&C::normalize_advantages)},
      {"normalize_rewards", tk::Bool(&C::normalize_rewards)},
      {"reward_clip", tk::Real(&C::reward_clip)},
      {"learning_rate", tk::Real(&C::learning_rate)},
      {"lr_decay", tk::Bool(&C::lr_decay)},
      {"rmsprop_rho", tk::Real(&C::rmsprop_rho)},
      {"rmsprop_epsilon", tk::Real(&C::rmsprop_epsilon)},
      {"max_grad_norm", tk::Real(&C::max_grad_norm)},
      {"max_staleness", tk::Int(&C::max_staleness)},
      {"stale_inverse_weighting", tk::Bool(&C::stale_inverse_weighting)},
      {"total_steps", tk::Int(&C::total_steps)},
      {"eval_every_steps", tk::Int(&C::eval_every_steps)},
      {"eval_episodes", tk::Int(&C::eval_episodes)},
      {"checkpoint_every_s", tk::Int(&C::checkpoint_every_s)},
      {"heartbeat_ms", tk::Int(&C::heartbeat_ms)},
      {"curriculum_start", tk::Real(&C::curriculum_start)},
      {"curriculum_steps", tk::Int(&C::curriculum_steps)},
      {"value_warmup_steps", tk::Int(&C::value_warmup_steps)},
      {"obstacles", tk::Obstacles(&C::obstacles)},
  });
  return keys;
}

}  // namespace

StatusOr<C> ParseA3cConfig(std::string_view text, const std::string& name, C base) {
  return tk::ApplyValidated(text, name, Keys(), std::move(base), kMaxConfigBytes,
                            config::ValidateA3cConfig);
}

StatusOr<C> LoadA3cConfigFile(const std::string& path, C base) {
  auto text = tk::ReadConfigText(path, kMaxConfigBytes);
  if (!text.ok()) return text.status();
  return ParseA3cConfig(*text, path, std::move(base));
}

std::string A3cConfigToToml(const C& c) {
  std::ostringstream o;
  o.precision(17);
  auto b = [](bool v) { return v ? "true" : "false"; };
  o << "# strider A3C run configuration (keys: see config/a3c_config.h)\n";
  o << "hardcore = " << b(c.hardcore) << "\nhistory = " << c.history << "\npolicy = \""
    << common::PolicyKindName(c.policy) << "\"\nlstm_size = " << c.lstm_size << "\nhidden = [";
  for (size_t k = 0; k < c.hidden.size(); ++k) o << (k ? ", " : "") << c.hidden[k];
  o << "]\n";
  // Only for a mixture, as ES's files, so that other runs' files stay as they were.
  if (c.policy == common::PolicyKind::kMixture) o << "gate_hidden = " << c.gate_hidden << "\n";
  o << "initial_log_std = " << c.initial_log_std << "\nseed = " << c.seed
    << "\nenvs_per_learner = " << c.envs_per_learner << "\nn_steps = " << c.n_steps
    << "\ngamma = " << c.gamma << "\ngae_lambda = " << c.gae_lambda
    << "\nvalue_coeff = " << c.value_coeff << "\nentropy_coeff = " << c.entropy_coeff
    << "\nnormalize_advantages = " << b(c.normalize_advantages)
    << "\nnormalize_rewards = " << b(c.normalize_rewards) << "\nreward_clip = " << c.reward_clip
    << "\nlearning_rate = " << c.learning_rate << "\nlr_decay = " << b(c.lr_decay)
    << "\nrmsprop_rho = " << c.rmsprop_rho << "\nrmsprop_epsilon = " << c.rmsprop_epsilon
    << "\nmax_grad_norm = " << c.max_grad_norm << "\nmax_staleness = " << c.max_staleness
    << "\nstale_inverse_weighting = " << b(c.stale_inverse_weighting)
    << "\ntotal_steps = " << c.total_steps << "\neval_every_steps = " << c.eval_every_steps
    << "\neval_episodes = " << c.eval_episodes << "\ncheckpoint_every_s = " << c.checkpoint_every_s
    << "\nheartbeat_ms = " << c.heartbeat_ms << "\n";
  o << "curriculum_start = " << c.curriculum_start << "\ncurriculum_steps = " << c.curriculum_steps
    << "\nobstacles = " << tk::ObstaclesToToml(c.obstacles) << "\n";
  // Only when set, so that the files of runs without it stay as they were.
  if (c.value_warmup_steps != 0) o << "value_warmup_steps = " << c.value_warmup_steps << "\n";
  o << tk::NetworkKeysToToml(c);
  return o.str();
}

}  // namespace strider::run
