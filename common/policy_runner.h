// The one place a trained policy turns observations into actions, for every
// caller (the ES evaluator, `evaluate`, `render`, the A3C in-run evaluation,
// the Python policy):
//   raw observation (24 floats) -> input transform (the normaliser, or
//   clip_scale: common/obs_transform.h) -> history stack (24 * history)
//   -> policy network (MLP, or LSTM with its state) -> action (4 floats in [-1, 1])
// It holds the per-episode state: the history and the recurrent state, both
// restarted by Reset at an episode's reset observation.
//
// For an MLP this is, operation for operation, what the evaluator ran before
// the runner existed, so every pinned trajectory and parameter hash holds.
//
// Lifetime: Reset borrows the parameters and the normaliser until the next
// Reset or the runner's end; the caller keeps them alive and unchanged.
// Thread-safety: one runner per thread (it owns scratch and state). Act and
// Reset allocate nothing.
#pragma once

#include <array>
#include <vector>

#include "common/normalizer.h"
#include "common/obs_history.h"
#include "common/obs_transform.h"
#include "common/policy_network.h"
#include "common/policy_spec.h"

namespace strider::common {

using PolicyAction = std::array<float, kPolicyActionSize>;

class PolicyRunner {
 public:
  // `spec` is valid (its config's validation: config/es_config.h); it fixes
  // the network, the history and the input transform.
  explicit PolicyRunner(const PolicySpec& spec);

  const PolicyNetwork& network() const { return network_; }
  int num_params() const { return network_.num_params(); }

  // Starts an episode at its reset observation `obs` (kPolicyObsSize raw
  // floats): the history restarts with it, the recurrent state is zero.
  // `params`: num_params() floats; `normalizer`: dim kPolicyObsSize (read
  // only with obs_transform = normalize). Returns the first action.
  PolicyAction Reset(const float* params, const ObsNormalizer& normalizer, const float* obs);
  // The next action, given the observation the previous action led to.
  // Requires a Reset before.
  PolicyAction Act(const float* obs);

 private:
  PolicyAction Forward();

  PolicyNetwork network_;
  ObsTransform transform_;
  ObservationHistory history_;
  std::vector<float> state_;  // network_.state_size() floats
  std::array<float, kPolicyObsSize> transformed_{};
  const float* params_ = nullptr;              // borrowed from Reset
  const ObsNormalizer* normalizer_ = nullptr;  // borrowed from Reset
};

}  // namespace strider::common
