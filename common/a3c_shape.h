// The actor-critic network an A3C config describes: input 24 * history, the
// configured hidden layers and activation for both the policy mean (or the
// LSTM's head, or each mixture expert's) and the value network, the
// convolutions before the LSTM, the mixture's gate, 4 actions, a tanh or
// softsign mean (so that the mean network is the ES policy network of the
// same kind and keys: PolicyConfigOf).
#pragma once

#include "common/a3c_config.h"
#include "common/actor_critic.h"
#include "common/policy_shape.h"

namespace strider::common {

inline ActorCriticShape A3cShape(const A3cConfig& c) {
  ActorCriticShape s;
  s.obs_dim = kPolicyObsSize * c.history;
  s.action_dim = kPolicyActionSize;
  s.policy_hidden = c.hidden;
  s.value_hidden = c.hidden;
  s.initial_log_std = c.initial_log_std;
  s.mean_unit = UnitOf(c.mean_output);
  s.hidden_unit = UnitOf(c.activation);
  s.lstm_size = c.policy == PolicyKind::kMlp ? 0 : c.lstm_size;
  s.gate_hidden = c.policy == PolicyKind::kMixture ? c.gate_hidden : 0;
  s.conv = ConvShape{.channels = c.history,
                     .length = kPolicyObsSize,
                     .filters = c.conv,
                     .kernels = c.conv_kernels};
  return s;
}

// The ES view of an A3C policy: the same network on the same stacked input,
// transformed alike (evaluate and render run it as they run an ES policy).
inline EsConfig PolicyConfigOf(const A3cConfig& c) {
  EsConfig e;
  e.hardcore = c.hardcore;
  e.history = c.history;
  e.policy = c.policy;
  e.hidden = c.hidden;
  e.lstm_size = c.lstm_size;
  e.gate_hidden = c.gate_hidden;
  e.conv = c.conv;
  e.conv_kernels = c.conv_kernels;
  e.activation = c.activation;
  e.mean_output = c.mean_output;
  e.obs_transform = c.obs_transform;
  return e;
}

}  // namespace strider::common
