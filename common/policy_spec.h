// A policy network's spec: the keys that fix its function (kind, input
// history, layers, units, input stage), and the shapes of its parts that they
// imply: input 24 * history, output 4 (one torque command per joint); for
// policy = mlp an MLP with the hidden layers, for policy = lstm the
// convolutions (if any) and an LSTM cell of lstm_size, then a head with them;
// for policy = mixture two such LSTM experts and a gate.
// common/policy_network.h runs any of them. An ES config is a PolicySpec plus
// its run's settings (config/es_config.h); an A3C config names one
// (config/a3c_config.h, PolicySpecOf), so the maths never see a run's config.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "base/enum_names.h"
#include "common/lstm_policy.h"
#include "common/mlp.h"
#include "common/obs_transform.h"
#include "common/units.h"
#include "env/observation.h"

namespace strider::common {

// The environment owns these sizes (env/observation.h); the policies take them from it.
inline constexpr int kPolicyObsSize = env::kObsSize;
inline constexpr int kPolicyActionSize = env::kActionSize;
// The largest parameter magnitude taken from a peer or a file. Beyond about
// 1e34, W x overflows to infinities of both signs on inputs clipped to +-5 and
// the action is NaN (which the walker refuses); trained policies stay below 100.
inline constexpr float kMaxAbsParam = 1e6f;

// The policy network's kind (common/policy_network.h).
enum class PolicyKind {
  kMlp,   // common/mlp.h: feed-forward; memory only through `history`
  kLstm,  // common/lstm_policy.h: an LSTM cell, its state reset at episode start, then an MLP head
  kMixture,  // common/mixture_policy.h: two LSTM experts and a gate (`strider mix`)
};

// "mlp" / "lstm" / "mixture": the names of config files and flags.
inline constexpr EnumName<PolicyKind> kPolicyKindNames[] = {
    {PolicyKind::kMlp, "mlp"}, {PolicyKind::kLstm, "lstm"}, {PolicyKind::kMixture, "mixture"}};
inline const char* PolicyKindName(PolicyKind k) { return NameOf(kPolicyKindNames, k); }
inline std::optional<PolicyKind> ParsePolicyKind(std::string_view name) {
  return ValueOf(kPolicyKindNames, name);
}
inline constexpr const char* kPolicyKindChoices = "\"mlp\", \"lstm\" or \"mixture\"";

// The defaults are ES's (config/es_config.h); the config keys of the same names.
struct PolicySpec {
  int history = 1;                       // observations stacked as the input (1 = none)
  PolicyKind policy = PolicyKind::kMlp;  // an MLP, or an LSTM cell followed by an MLP head
  std::vector<int> hidden = {40, 40};    // the MLP's hidden layers (for kLstm: the head's)
  int lstm_size = 32;                    // kLstm, kMixture: H, floats in the cell's h and c
  int gate_hidden = 16;                  // kMixture: the gate's hidden units; else unused
  // kLstm only: 1-D convolutions before the cell, over the input seen as
  // `history` channels of 24 features (stride 1, padding kernel / 2, each
  // with a leaky ReLU; common/conv_stack.h): each layer's output channels,
  // and its kernel width (as many as conv). Empty = none: the cell reads the
  // input itself. The head still reads [input ; h'] (common/lstm_policy.h).
  std::vector<int> conv = {};
  std::vector<int> conv_kernels = {};
  // The hidden layers' unit (the MLP's, the head's) and the output layer's
  // squashing (common/units.h).
  Activation activation = Activation::kTanh;
  MeanOutput mean_output = MeanOutput::kTanh;
  // What each raw observation becomes before the history stack
  // (common/obs_transform.h): the running normaliser, or a fixed clip and scale.
  ObsTransform obs_transform = ObsTransform::kNormalize;
};

// The MLP of policy = mlp (whatever spec.policy says).
inline MlpShape PolicyShape(const PolicySpec& spec) {
  MlpShape s;
  s.input = kPolicyObsSize * spec.history;
  s.hidden = spec.hidden;
  s.output = kPolicyActionSize;
  s.hidden_unit = UnitOf(spec.activation);
  s.output_unit = UnitOf(spec.mean_output);
  return s;
}

// The convolutions of `spec` over its input: history channels of 24 features.
inline ConvShape PolicyConvShape(const PolicySpec& spec) {
  return ConvShape{.channels = spec.history,
                   .length = kPolicyObsSize,
                   .filters = spec.conv,
                   .kernels = spec.conv_kernels};
}

inline LstmShape PolicyLstmShape(const PolicySpec& spec) {
  LstmShape s;
  s.input = kPolicyObsSize * spec.history;
  s.cell = spec.lstm_size;
  s.head_hidden = spec.hidden;
  s.output = kPolicyActionSize;
  s.conv = PolicyConvShape(spec);
  s.hidden_unit = UnitOf(spec.activation);
  s.output_unit = UnitOf(spec.mean_output);
  return s;
}

}  // namespace strider::common
