#include "common/policy_network.h"

#include <string>

#include "common/policy_shape.h"

namespace strider::common {

PolicyNetwork::PolicyNetwork(const EsConfig& config)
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

int PolicyNumParams(const EsConfig& config) { return PolicyNetwork(config).num_params(); }

std::string DescribePolicy(const EsConfig& c) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, GCC bug 105651)
  // on `"literal" + std::string&&` once inlined here, which -Werror would fail.
  std::string s = PolicyKindName(c.policy);
  if (c.policy == PolicyKind::kLstm) s.append(" ").append(std::to_string(c.lstm_size));
  if (c.policy == PolicyKind::kMixture) {
    s.append(" of lstm ").append(std::to_string(c.lstm_size));
    s.append(", gate ").append(std::to_string(c.gate_hidden));
  }
  s.append(", history ").append(std::to_string(c.history)).append(", hidden [");
  for (size_t k = 0; k < c.hidden.size(); ++k) {
    s.append(k ? ", " : "").append(std::to_string(c.hidden[k]));
  }
  return s + "]";
}

StatusOr<std::vector<float>> WarmStartParams(const EsConfig& from,
                                             const std::vector<float>& from_params,
                                             const EsConfig& to,
                                             const std::vector<float>& to_init) {
  if (static_cast<int>(from_params.size()) != PolicyNumParams(from)) {
    return Status::Error("it holds " + std::to_string(from_params.size()) +
                         " parameters, its configuration's network has " +
                         std::to_string(PolicyNumParams(from)) + "; the checkpoint is damaged");
  }
  const bool same_stack = from.history == to.history && from.hidden == to.hidden;
  if (same_stack && from.policy == to.policy &&
      (to.policy == PolicyKind::kMlp || from.lstm_size == to.lstm_size) &&
      (to.policy != PolicyKind::kMixture || from.gate_hidden == to.gate_hidden)) {
    return from_params;
  }
  if (same_stack && from.policy == PolicyKind::kMlp && to.policy == PolicyKind::kLstm) {
    const PolicyNetwork mlp(from), lstm(to);
    std::vector<float> p = LstmFromMlp(*lstm.lstm(), to_init, *mlp.mlp(), from_params.data());
    if (!p.empty()) return p;
  }
  return Status::Error("its policy (" + DescribePolicy(from) + ") does not fit this run's (" +
                       DescribePolicy(to) +
                       "); warm starts need the same network, or an MLP into an LSTM with the "
                       "same history and hidden layers");
}

}  // namespace strider::common
