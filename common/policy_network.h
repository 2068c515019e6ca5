// The policy network a PolicySpec describes (common/policy_spec.h), whichever
// its kind: an Mlp, or an LstmPolicy with its recurrent state. What every caller
// that sizes, initialises or steps "the policy" uses, so none of them
// switches on the kind itself.
//
// Thread-safety: as the network it wraps: Step writes per-object scratch, so
// one PolicyNetwork per thread; everything else is const-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/lstm_policy.h"
#include "common/mixture_policy.h"
#include "common/mlp.h"
#include "common/policy_spec.h"

namespace strider::common {

class PolicyNetwork {
 public:
  // `spec` is valid (its config's validation: config/es_config.h).
  explicit PolicyNetwork(const PolicySpec& spec);

  PolicyKind kind() const {
    return lstm_ ? PolicyKind::kLstm : mixture_ ? PolicyKind::kMixture : PolicyKind::kMlp;
  }
  int num_params() const {
    return lstm_ ? lstm_->num_params() : mixture_ ? mixture_->num_params() : mlp_->num_params();
  }
  // Floats of the network's input: 24 * history.
  int input_size() const { return input_size_; }
  // Floats of the recurrent state carried from step to step (0 for an MLP;
  // [h | c] for an LSTM, both experts' for a mixture), zero at an episode's start.
  int state_size() const {
    return lstm_ ? lstm_->state_size() : mixture_ ? mixture_->state_size() : 0;
  }
  // The network of its kind; the others are null.
  const Mlp* mlp() const { return mlp_ ? &*mlp_ : nullptr; }
  const LstmPolicy* lstm() const { return lstm_ ? &*lstm_ : nullptr; }
  const MixturePolicy* mixture() const { return mixture_ ? &*mixture_ : nullptr; }

  // The InitParams of `seed` of its kind's network.
  std::vector<float> InitParams(uint64_t seed) const;
  // One step: params num_params() floats, input input_size(), state
  // state_size() (read and replaced; ignored for an MLP), action 4 floats.
  // For an MLP exactly Mlp::Forward. Allocates nothing.
  void Step(const float* params, const float* input, float* state, float* action) const;

 private:
  int input_size_;
  std::optional<Mlp> mlp_;
  std::optional<LstmPolicy> lstm_;
  std::optional<MixturePolicy> mixture_;
};

// PolicyNetwork(spec).num_params().
int PolicyNumParams(const PolicySpec& spec);

// "mlp, history 1, hidden [40, 40]" / "lstm 32, history 1, hidden [40, 40]" /
// "mixture of lstm 32, gate 16, history 1, hidden [40, 40]" /
// "lstm 128, conv [32, 64] kernels [3, 2], history 4, hidden [64], activation
// leaky_relu, mean_output softsign, obs_transform clip_scale": the network of
// a spec (every key that shapes it or its input; the last three only where
// not the defaults), for messages.
std::string DescribePolicy(const PolicySpec& spec);

// The parameters a run of spec `to` starts from when warm-started from a
// policy of spec `from` with parameters `from_params` (PolicyNumParams(from)
// floats), given the run's own initial parameters `to_init`:
//  - the same network (kind, history, hidden, activation, mean_output,
//    obs_transform, and lstm_size, conv and conv_kernels for an LSTM, with
//    gate_hidden for a mixture): from_params as they are;
//  - an MLP into an LSTM with the same history, hidden layers, activation,
//    mean_output and obs_transform (whatever the LSTM's convolutions):
//    LstmFromMlp (lstm_policy.h) with the convolutions' and the cell's
//    parameters from to_init, which acts exactly as the MLP until training
//    changes it;
//  - anything else: an error naming both networks (kInvalidArgument; a
//    parameter count that is not `from`'s network's: kCorruptData).
StatusOr<std::vector<float>> WarmStartParams(const PolicySpec& from,
                                             const std::vector<float>& from_params,
                                             const PolicySpec& to,
                                             const std::vector<float>& to_init);

}  // namespace strider::common
