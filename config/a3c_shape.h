// The actor-critic network an A3C config describes: input 24 * history, the
// configured hidden layers and activation for both the policy mean (or the
// LSTM's head, or each mixture expert's) and the value network, the
// convolutions before the LSTM, the mixture's gate, 4 actions, a tanh or
// softsign mean (so that the mean network is the ES policy network of the
// same kind and keys: PolicyConfigOf).
#pragma once

#include "common/actor_critic.h"
#include "common/policy_spec.h"
#include "config/a3c_config.h"

namespace strider::config {

inline common::ActorCriticShape A3cShape(const A3cConfig& c) {
  common::ActorCriticShape s;
  s.obs_dim = common::kPolicyObsSize * c.history;
  s.action_dim = common::kPolicyActionSize;
  s.policy_hidden = c.hidden;
  s.value_hidden = c.hidden;
  s.initial_log_std = c.initial_log_std;
  s.mean_unit = common::UnitOf(c.mean_output);
  s.hidden_unit = common::UnitOf(c.activation);
  s.lstm_size = c.policy == common::PolicyKind::kMlp ? 0 : c.lstm_size;
  s.gate_hidden = c.policy == common::PolicyKind::kMixture ? c.gate_hidden : 0;
  s.conv = common::PolicyConvShape(c);
  return s;
}

// The ES view of an A3C policy: the same network on the same stacked input,
// transformed alike (evaluate and render run it as they run an ES policy).
inline EsConfig PolicyConfigOf(const A3cConfig& c) {
  EsConfig e;
  static_cast<common::PolicySpec&>(e) = c;
  e.hardcore = c.hardcore;
  return e;
}

}  // namespace strider::config
