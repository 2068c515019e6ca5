#include "proto/convert.h"

#include <cmath>

namespace strider::proto {
namespace {

// The curriculum's fields stay unset at their defaults, so that a config
// without a curriculum has the same wire bytes as before the fields existed.
template <typename Msg>
void SetCurriculum(double start, uint32_t obstacles, Msg* out) {
  if (start != 1.0) {
    out->set_curriculum_start(start);
  } else {
    out->clear_curriculum_start();
  }
  out->set_obstacles(obstacles == env::kAllObstacles ? 0 : obstacles);
}

wire::PolicyKind PolicyToWire(common::PolicyKind kind) {
  switch (kind) {
    case common::PolicyKind::kLstm:
      return wire::POLICY_LSTM;
    case common::PolicyKind::kMixture:
      return wire::POLICY_MIXTURE;
    default:
      return wire::POLICY_MLP;
  }
}

// The wire's policy enum is open: any number may arrive.
StatusOr<common::PolicyKind> PolicyFromWire(int kind) {
  switch (kind) {
    case wire::POLICY_MLP:
      return common::PolicyKind::kMlp;
    case wire::POLICY_LSTM:
      return common::PolicyKind::kLstm;
    case wire::POLICY_MIXTURE:
      return common::PolicyKind::kMixture;
    default:
      return Status::CorruptData(
          "config: policy " + std::to_string(kind) + " is unknown (" + common::kPolicyKindChoices +
          " are); the peer or file is from a newer strider: upgrade this one");
  }
}

// The network keys both configs carry (conv, units, input stage); each left
// unset at its default, so that a config without them has the bytes it had
// before the fields existed.
template <typename Config, typename Msg>
void SetNetworkKeys(const Config& c, Msg* out) {
  out->clear_conv();
  for (int v : c.conv) out->add_conv(static_cast<uint32_t>(v));
  out->clear_conv_kernels();
  for (int v : c.conv_kernels) out->add_conv_kernels(static_cast<uint32_t>(v));
  out->set_activation(c.activation == common::Activation::kLeakyRelu ? wire::ACTIVATION_LEAKY_RELU
                                                                     : wire::ACTIVATION_TANH);
  out->set_mean_output(c.mean_output == common::MeanOutput::kSoftsign ? wire::MEAN_OUTPUT_SOFTSIGN
                                                                      : wire::MEAN_OUTPUT_TANH);
  out->set_obs_transform(c.obs_transform == common::ObsTransform::kClipScale
                             ? wire::OBS_TRANSFORM_CLIP_SCALE
                             : wire::OBS_TRANSFORM_NORMALIZE);
}

Status NewerEnum(const char* key, int value, const char* choices) {
  return Status::CorruptData(std::string("config: ") + key + " " + std::to_string(value) +
                             " is unknown (" + choices +
                             " are); the peer or file is from a newer strider: upgrade this one");
}

// The network keys of `m` into `c`; the wire's enums are open, and a list
// longer than validation allows is refused before it is copied.
template <typename Msg, typename Config>
Status GetNetworkKeys(const Msg& m, Config* c) {
  if (m.conv_size() > 8 || m.conv_kernels_size() > 8)
    return Status::CorruptData("config: conv and conv_kernels must list at most 8 layers");
  auto i = [](uint32_t v) { return v > 0x7fffffffu ? -1 : static_cast<int>(v); };
  c->conv.clear();
  for (uint32_t v : m.conv()) c->conv.push_back(i(v));
  c->conv_kernels.clear();
  for (uint32_t v : m.conv_kernels()) c->conv_kernels.push_back(i(v));
  switch (m.activation()) {
    case wire::ACTIVATION_TANH:
      c->activation = common::Activation::kTanh;
      break;
    case wire::ACTIVATION_LEAKY_RELU:
      c->activation = common::Activation::kLeakyRelu;
      break;
    default:
      return NewerEnum("activation", m.activation(), common::kActivationChoices);
  }
  switch (m.mean_output()) {
    case wire::MEAN_OUTPUT_TANH:
      c->mean_output = common::MeanOutput::kTanh;
      break;
    case wire::MEAN_OUTPUT_SOFTSIGN:
      c->mean_output = common::MeanOutput::kSoftsign;
      break;
    default:
      return NewerEnum("mean_output", m.mean_output(), common::kMeanOutputChoices);
  }
  switch (m.obs_transform()) {
    case wire::OBS_TRANSFORM_NORMALIZE:
      c->obs_transform = common::ObsTransform::kNormalize;
      break;
    case wire::OBS_TRANSFORM_CLIP_SCALE:
      c->obs_transform = common::ObsTransform::kClipScale;
      break;
    default:
      return NewerEnum("obs_transform", m.obs_transform(), common::kObsTransformChoices);
  }
  return Status::Ok();
}

}  // namespace

void ToWire(const config::EsConfig& c, wire::EsConfigMsg* out) {
  out->set_hardcore(c.hardcore);
  out->set_history(static_cast<uint32_t>(c.history));
  out->set_max_episode_steps(static_cast<uint32_t>(c.max_episode_steps));
  out->clear_hidden();
  for (int h : c.hidden) out->add_hidden(static_cast<uint32_t>(h));
  out->set_seed(c.seed);
  out->set_population(static_cast<uint32_t>(c.population));
  out->set_pairs_per_unit(static_cast<uint32_t>(c.pairs_per_unit));
  if (c.episodes_per_candidate != 1)
    out->set_episodes_per_candidate(static_cast<uint32_t>(c.episodes_per_candidate));
  out->set_sigma(c.sigma);
  out->set_step_size(c.step_size);
  out->set_l2_coeff(c.l2_coeff);
  out->set_fall_penalty(c.fall_penalty);
  out->set_adaptive_episode_cap(c.adaptive_episode_cap);
  out->set_generations(static_cast<uint32_t>(c.generations));
  out->set_eval_every(static_cast<uint32_t>(c.eval_every));
  out->set_eval_episodes(static_cast<uint32_t>(c.eval_episodes));
  out->set_checkpoint_every(static_cast<uint32_t>(c.checkpoint_every));
  out->set_lease_ms(static_cast<uint32_t>(c.lease_ms));
  out->set_heartbeat_ms(static_cast<uint32_t>(c.heartbeat_ms));
  out->set_policy(PolicyToWire(c.policy));
  out->set_lstm_size(static_cast<uint32_t>(c.lstm_size));
  // Only a mixture has a gate: other configs' bytes stay as they were.
  out->set_gate_hidden(
      c.policy == common::PolicyKind::kMixture ? static_cast<uint32_t>(c.gate_hidden) : 0);
  SetCurriculum(c.curriculum_start, c.obstacles, out);
  out->set_curriculum_generations(static_cast<uint32_t>(c.curriculum_generations));
  out->set_verify(c.verify);
  out->set_stall_steps(static_cast<uint32_t>(c.stall_steps));
  out->set_stall_penalty(c.stall_penalty);
  out->set_mix_share(c.mix_share);
  out->set_mix_obstacles(c.mix_obstacles == env::kAllObstacles ? 0 : c.mix_obstacles);
  if (c.mix_curriculum_start != 1.0) {
    out->set_mix_curriculum_start(c.mix_curriculum_start);
  } else {
    out->clear_mix_curriculum_start();
  }
  if (c.mix_fall_penalty) {
    out->set_mix_fall_penalty(*c.mix_fall_penalty);
  } else {
    out->clear_mix_fall_penalty();
  }
  SetNetworkKeys(c, out);
}

StatusOr<config::EsConfig> FromWire(const wire::EsConfigMsg& m) {
  // Values beyond int range are mapped to -1 so that validation refuses them.
  auto i = [](uint32_t v) { return v > 0x7fffffffu ? -1 : static_cast<int>(v); };
  config::EsConfig c;
  c.hardcore = m.hardcore();
  c.history = i(m.history());
  c.max_episode_steps = i(m.max_episode_steps());
  if (m.hidden_size() > 8)
    return Status::CorruptData("config: hidden must list 1 to 8 layer sizes");
  c.hidden.clear();
  for (uint32_t h : m.hidden()) c.hidden.push_back(i(h));
  c.seed = m.seed();
  c.population = i(m.population());
  c.pairs_per_unit = i(m.pairs_per_unit());
  c.episodes_per_candidate = m.episodes_per_candidate() == 0 ? 1 : i(m.episodes_per_candidate());
  c.sigma = m.sigma();
  c.step_size = m.step_size();
  c.l2_coeff = m.l2_coeff();
  c.fall_penalty = m.fall_penalty();
  c.adaptive_episode_cap = m.adaptive_episode_cap();
  c.generations = i(m.generations());
  c.eval_every = i(m.eval_every());
  c.eval_episodes = i(m.eval_episodes());
  c.checkpoint_every = i(m.checkpoint_every());
  c.lease_ms = i(m.lease_ms());
  c.heartbeat_ms = i(m.heartbeat_ms());
  auto policy = PolicyFromWire(m.policy());
  if (!policy.ok()) return policy.status();
  c.policy = *policy;
  // Older writers sent no lstm_size: theirs are MLP configs, and the field is
  // then unused; an LSTM config must carry it.
  if (m.lstm_size() != 0 || c.policy == common::PolicyKind::kLstm) c.lstm_size = i(m.lstm_size());
  if (c.policy == common::PolicyKind::kMixture) c.lstm_size = i(m.lstm_size());
  // A mixture must carry its gate's size (0 is refused by validation).
  if (m.gate_hidden() != 0 || c.policy == common::PolicyKind::kMixture)
    c.gate_hidden = i(m.gate_hidden());
  c.curriculum_start = m.has_curriculum_start() ? m.curriculum_start() : 1.0;
  c.curriculum_generations = i(m.curriculum_generations());
  c.obstacles = m.obstacles() == 0 ? env::kAllObstacles : m.obstacles();
  c.verify = m.verify();
  c.stall_steps = i(m.stall_steps());
  c.stall_penalty = m.stall_penalty();
  c.mix_share = m.mix_share();
  c.mix_obstacles = m.mix_obstacles() == 0 ? env::kAllObstacles : m.mix_obstacles();
  c.mix_curriculum_start = m.has_mix_curriculum_start() ? m.mix_curriculum_start() : 1.0;
  if (m.has_mix_fall_penalty()) c.mix_fall_penalty = m.mix_fall_penalty();
  if (Status s = GetNetworkKeys(m, &c); !s.ok()) return s;
  if (Status s = config::ValidateEsConfig(c); !s.ok()) return s;
  return c;
}

bool SameEsConfig(const config::EsConfig& a, const config::EsConfig& b) {
  wire::EsConfigMsg ma, mb;
  ToWire(a, &ma);
  ToWire(b, &mb);
  return ma.SerializeAsString() == mb.SerializeAsString();
}

void ToWire(const config::A3cConfig& c, wire::A3cConfigMsg* out) {
  out->set_hardcore(c.hardcore);
  out->clear_hidden();
  for (int h : c.hidden) out->add_hidden(static_cast<uint32_t>(h));
  out->set_initial_log_std(c.initial_log_std);
  out->set_seed(c.seed);
  out->set_envs_per_learner(static_cast<uint32_t>(c.envs_per_learner));
  out->set_n_steps(static_cast<uint32_t>(c.n_steps));
  out->set_gamma(c.gamma);
  out->set_gae_lambda(c.gae_lambda);
  out->set_value_coeff(c.value_coeff);
  out->set_entropy_coeff(c.entropy_coeff);
  out->set_normalize_advantages(c.normalize_advantages);
  out->set_normalize_rewards(c.normalize_rewards);
  out->set_reward_clip(c.reward_clip);
  out->set_learning_rate(c.learning_rate);
  out->set_lr_decay(c.lr_decay);
  out->set_rmsprop_rho(c.rmsprop_rho);
  out->set_rmsprop_epsilon(c.rmsprop_epsilon);
  out->set_max_grad_norm(c.max_grad_norm);
  out->set_max_staleness(static_cast<uint32_t>(c.max_staleness));
  out->set_stale_inverse_weighting(c.stale_inverse_weighting);
  out->set_total_steps(c.total_steps);
  out->set_eval_every_steps(c.eval_every_steps);
  out->set_eval_episodes(static_cast<uint32_t>(c.eval_episodes));
  out->set_checkpoint_every_s(static_cast<uint32_t>(c.checkpoint_every_s));
  out->set_heartbeat_ms(static_cast<uint32_t>(c.heartbeat_ms));
  // Defaults stay unset, so that a config without memory has the bytes it had
  // before these fields existed.
  const config::A3cConfig defaults;
  out->set_history(c.history == defaults.history ? 0 : static_cast<uint32_t>(c.history));
  out->set_policy(PolicyToWire(c.policy));
  out->set_lstm_size(c.lstm_size == defaults.lstm_size ? 0 : static_cast<uint32_t>(c.lstm_size));
  SetCurriculum(c.curriculum_start, c.obstacles, out);
  out->set_curriculum_steps(c.curriculum_steps);
  out->set_value_warmup_steps(c.value_warmup_steps);
  // Only for a mixture (as EsConfigMsg's), so other runs' bytes stay as they were.
  out->set_gate_hidden(
      c.policy == common::PolicyKind::kMixture ? static_cast<uint32_t>(c.gate_hidden) : 0);
  SetNetworkKeys(c, out);
}

StatusOr<config::A3cConfig> FromWire(const wire::A3cConfigMsg& m) {
  auto i = [](uint32_t v) { return v > 0x7fffffffu ? -1 : static_cast<int>(v); };
  config::A3cConfig c;
  c.hardcore = m.hardcore();
  if (m.hidden_size() > 8)
    return Status::CorruptData("config: hidden must list 1 to 8 layer sizes");
  c.hidden.clear();
  for (uint32_t h : m.hidden()) c.hidden.push_back(i(h));
  c.initial_log_std = m.initial_log_std();
  c.seed = m.seed();
  c.envs_per_learner = i(m.envs_per_learner());
  c.n_steps = i(m.n_steps());
  c.gamma = m.gamma();
  c.gae_lambda = m.gae_lambda();
  c.value_coeff = m.value_coeff();
  c.entropy_coeff = m.entropy_coeff();
  c.normalize_advantages = m.normalize_advantages();
  c.normalize_rewards = m.normalize_rewards();
  c.reward_clip = m.reward_clip();
  c.learning_rate = m.learning_rate();
  c.lr_decay = m.lr_decay();
  c.rmsprop_rho = m.rmsprop_rho();
  c.rmsprop_epsilon = m.rmsprop_epsilon();
  c.max_grad_norm = m.max_grad_norm();
  c.max_staleness = i(m.max_staleness());
  c.stale_inverse_weighting = m.stale_inverse_weighting();
  c.total_steps = m.total_steps();
  c.eval_every_steps = m.eval_every_steps();
  c.eval_episodes = i(m.eval_episodes());
  c.checkpoint_every_s = i(m.checkpoint_every_s());
  c.heartbeat_ms = i(m.heartbeat_ms());
  if (m.history() != 0) c.history = i(m.history());
  auto policy = PolicyFromWire(m.policy());
  if (!policy.ok()) return policy.status();
  c.policy = *policy;
  if (m.lstm_size() != 0) c.lstm_size = i(m.lstm_size());
  // A mixture without its gate's size is refused (0 fails validation).
  if (m.gate_hidden() != 0 || c.policy == common::PolicyKind::kMixture)
    c.gate_hidden = i(m.gate_hidden());
  c.curriculum_start = m.has_curriculum_start() ? m.curriculum_start() : 1.0;
  c.curriculum_steps = m.curriculum_steps();
  c.value_warmup_steps = m.value_warmup_steps();
  c.obstacles = m.obstacles() == 0 ? env::kAllObstacles : m.obstacles();
  if (Status s = GetNetworkKeys(m, &c); !s.ok()) return s;
  if (Status s = config::ValidateA3cConfig(c); !s.ok()) return s;
  return c;
}

bool SameA3cConfig(const config::A3cConfig& a, const config::A3cConfig& b) {
  wire::A3cConfigMsg ma, mb;
  ToWire(a, &ma);
  ToWire(b, &mb);
  return ma.SerializeAsString() == mb.SerializeAsString();
}

void ToWire(const common::ObsStats& s, wire::ObsStatsMsg* out) {
  out->mutable_sum()->Assign(s.sum.begin(), s.sum.end());
  out->mutable_sumsq()->Assign(s.sumsq.begin(), s.sumsq.end());
  out->set_count(s.count);
}

StatusOr<common::ObsStats> FromWire(const wire::ObsStatsMsg& m, int dim) {
  if (m.sum_size() != dim || m.sumsq_size() != dim) {
    return Status::CorruptData("observation statistics have " + std::to_string(m.sum_size()) + "/" +
                               std::to_string(m.sumsq_size()) + " entries, expected " +
                               std::to_string(dim));
  }
  const double count = m.count();
  if (!std::isfinite(count) || count < 0 || count > 0x1p53 || std::floor(count) != count) {
    return Status::CorruptData("observation statistics count is not a whole number in [0, 2^53]");
  }
  common::ObsStats s(dim);
  for (int k = 0; k < dim; ++k) {
    if (!std::isfinite(m.sum(k)) || !std::isfinite(m.sumsq(k)) || m.sumsq(k) < 0) {
      return Status::CorruptData("observation statistics entry " + std::to_string(k) +
                                 " is not finite (or its sum of squares is negative)");
    }
    // Bounded as sums of `count` observations within +-kMaxAbsObservation
    // are, so that the normaliser built from them (and from any merge of
    // them) is finite in float.
    if (std::abs(m.sum(k)) > count * kMaxAbsObservation ||
        m.sumsq(k) > count * kMaxAbsObservation * kMaxAbsObservation) {
      return Status::CorruptData("observation statistics entry " + std::to_string(k) +
                                 " is too large for " + std::to_string(count) + " observations");
    }
    s.sum[k] = m.sum(k);
    s.sumsq[k] = m.sumsq(k);
  }
  s.count = m.count();
  return s;
}

}  // namespace strider::proto
