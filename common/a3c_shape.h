// The actor-critic network an A3C config describes: input 24 * history, the
// configured hidden layers for both the policy mean (or the LSTM's head) and
// the value network, 4 actions, a tanh mean (so that the mean network is the
// ES policy network of the same kind).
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
  s.squash_mean = true;
  s.lstm_size = c.policy == PolicyKind::kLstm ? c.lstm_size : 0;
  return s;
}

// The ES view of an A3C policy: the same network on the same stacked input
// (evaluate and render run it as they run an ES policy).
inline EsConfig PolicyConfigOf(const A3cConfig& c) {
  EsConfig e;
  e.hardcore = c.hardcore;
  e.history = c.history;
  e.policy = c.policy;
  e.hidden = c.hidden;
  e.lstm_size = c.lstm_size;
  return e;
}

}  // namespace strider::common
