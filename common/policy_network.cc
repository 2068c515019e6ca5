#include "common/policy_network.h"

#include <string>

#include "common/policy_spec.h"

namespace strider::common {

PolicyNetwork::PolicyNetwork(const PolicySpec& config)
    : input_size_(kPolicyObsSize * config.history) {
  if (config.policy == PolicyKind::kLstm) {
    lstm_.emplace(PolicyLstmShape(config));
  } else if (config.policy == PolicyKind::kMixture) {
    mixture_.emplace(
        MixtureShape{.expert = PolicyLstmShape(config), .gate_hidden = config.gate_hidden});
  } else {
    mlp_.emplace(PolicyShape(config));
  }
}

std::vector<float> PolicyNetwork::InitParams(uint64_t seed) const {
  if (mixture_) return mixture_->InitParams(seed);
  return lstm_ ? lstm_->InitParams(seed) : mlp_->InitParams(seed);
}

void PolicyNetwork::Step(const float* params, const float* input, float* state,
                         float* action) const {
  if (lstm_) {
    lstm_->Step(params, input, state, action);
  } else if (mixture_) {
    mixture_->Step(params, input, state, action);
  } else {
    mlp_->Forward(params, input, action);
  }
}

int PolicyNumParams(const PolicySpec& config) { return PolicyNetwork(config).num_params(); }

namespace {

// "[a, b, c]", appended to s.
void AppendList(const std::vector<int>& v, std::string* s) {
  s->append("[");
  for (size_t k = 0; k < v.size(); ++k) s->append(k ? ", " : "").append(std::to_string(v[k]));
  s->append("]");
}

}  // namespace

std::string DescribePolicy(const PolicySpec& c) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, GCC bug 105651)
  // on `"literal" + std::string&&` once inlined here, which -Werror would fail.
  std::string s = PolicyKindName(c.policy);
  if (c.policy == PolicyKind::kLstm) s.append(" ").append(std::to_string(c.lstm_size));
  if (c.policy == PolicyKind::kMixture) {
    s.append(" of lstm ").append(std::to_string(c.lstm_size));
    s.append(", gate ").append(std::to_string(c.gate_hidden));
  }
  if (!c.conv.empty()) {
    s.append(", conv ");
    AppendList(c.conv, &s);
    s.append(" kernels ");
    AppendList(c.conv_kernels, &s);
  }
  s.append(", history ").append(std::to_string(c.history)).append(", hidden ");
  AppendList(c.hidden, &s);
  // The other keys only where they are not the defaults, so that the
  // description of every network made before them is unchanged.
  if (c.activation != Activation::kTanh)
    s.append(", activation ").append(ActivationName(c.activation));
  if (c.mean_output != MeanOutput::kTanh)
    s.append(", mean_output ").append(MeanOutputName(c.mean_output));
  if (c.obs_transform != ObsTransform::kNormalize)
    s.append(", obs_transform ").append(ObsTransformName(c.obs_transform));
  return s;
}

StatusOr<std::vector<float>> WarmStartParams(const PolicySpec& from,
                                             const std::vector<float>& from_params,
                                             const PolicySpec& to,
                                             const std::vector<float>& to_init) {
  if (static_cast<int>(from_params.size()) != PolicyNumParams(from)) {
    return Status::CorruptData("it holds " + std::to_string(from_params.size()) +
                               " parameters, its configuration's network has " +
                               std::to_string(PolicyNumParams(from)) +
                               "; the checkpoint is damaged");
  }
  // The same input stage and units, or the parameters would mean another function.
  const bool same_stack = from.history == to.history && from.hidden == to.hidden &&
                          from.activation == to.activation && from.mean_output == to.mean_output &&
                          from.obs_transform == to.obs_transform;
  if (same_stack && from.policy == to.policy &&
      (to.policy == PolicyKind::kMlp || from.lstm_size == to.lstm_size) &&
      (to.policy != PolicyKind::kMixture || from.gate_hidden == to.gate_hidden) &&
      from.conv == to.conv && from.conv_kernels == to.conv_kernels) {
    return from_params;
  }
  // The head reads the raw input, so an MLP fits an LSTM with convolutions
  // too: they and the cell start from to_init, and the head ignores them.
  if (same_stack && from.policy == PolicyKind::kMlp && to.policy == PolicyKind::kLstm) {
    const PolicyNetwork mlp(from), lstm(to);
    std::vector<float> p = LstmFromMlp(*lstm.lstm(), to_init, *mlp.mlp(), from_params.data());
    if (!p.empty()) return p;
  }
  return Status::InvalidArgument(
      "its policy (" + DescribePolicy(from) + ") does not fit this run's (" + DescribePolicy(to) +
      "); warm starts need the same network, or an MLP into an LSTM with the "
      "same history, hidden layers, activation, mean_output and obs_transform");
}

}  // namespace strider::common
