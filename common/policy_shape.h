// The network an ES config implies: input 24 * history, output 4 (one torque
// command per joint); for policy = mlp an MLP with the configured hidden
// layers, for policy = lstm the configured convolutions (if any) and an LSTM
// cell of lstm_size, then a head with them; the units as `activation` and
// `mean_output` say.
// common/policy_network.h runs either.
#pragma once

#include "common/es_config.h"
#include "common/lstm_policy.h"
#include "common/mlp.h"
#include "env/observation.h"

namespace strider::common {

// The environment owns these sizes (env/observation.h); the policies take them from it.
inline constexpr int kPolicyObsSize = env::kObsSize;
inline constexpr int kPolicyActionSize = env::kActionSize;
// The largest parameter magnitude taken from a peer or a file. Beyond about
// 1e34, W x overflows to infinities of both signs on inputs clipped to +-5 and
// the action is NaN (which the walker refuses); trained policies stay below 100.
inline constexpr float kMaxAbsParam = 1e6f;

// The MLP of policy = mlp (whatever config.policy says).
inline MlpShape PolicyShape(const EsConfig& config) {
  MlpShape s;
  s.input = kPolicyObsSize * config.history;
  s.hidden = config.hidden;
  s.output = kPolicyActionSize;
  s.hidden_unit = UnitOf(config.activation);
  s.output_unit = UnitOf(config.mean_output);
  return s;
}

// The convolutions of `config` over its input: history channels of 24 features.
inline ConvShape PolicyConvShape(const EsConfig& config) {
  return ConvShape{.channels = config.history,
                   .length = kPolicyObsSize,
                   .filters = config.conv,
                   .kernels = config.conv_kernels};
}

inline LstmShape PolicyLstmShape(const EsConfig& config) {
  LstmShape s;
  s.input = kPolicyObsSize * config.history;
  s.cell = config.lstm_size;
  s.head_hidden = config.hidden;
  s.output = kPolicyActionSize;
  s.conv = PolicyConvShape(config);
  s.hidden_unit = UnitOf(config.activation);
  s.output_unit = UnitOf(config.mean_output);
  return s;
}

}  // namespace strider::common
