// Validation of the A3C messages, on top of the bounded decoding of
// proto/codec.h: what the parameter server checks of a push and what a
// learner checks of the parameters it is sent, before either touches
// anything. Errors say what was wrong; the caller counts and drops.
#pragma once

#include <optional>
#include <string>

#include "base/status.h"
#include "common/normalizer.h"
#include "config/a3c_config.h"
#include "proto/wire.pb.h"

namespace strider::proto {

// The largest gradient entry a push may carry: honest ones stay orders of
// magnitude below (they are clipped to max_grad_norm after this check).
inline constexpr double kMaxAbsGradient = 1e6;

// A push of a run with `config` and a model of `num_params` parameters:
// gradient size, every entry finite and within +-kMaxAbsGradient, steps in
// [1, envs_per_learner * n_steps], observation sums of 24 dimensions whose
// count equals the steps, episode outcomes finite and of 1 to 100,000 steps,
// no more episodes than steps. Returns the rollout's observation statistics.
// (Versions and sequence numbers are the parameter server's rules.)
StatusOr<common::ObsStats> ValidateA3cPush(const config::A3cConfig& config, int num_params,
                                           const wire::A3cPush& push);

// Parameters for a model of `num_params`: that many finite parameters within
// +-kMaxAbsParam, a normaliser of 24 finite means and positive finite stds.
Status ValidateA3cParams(const wire::A3cParams& params, int num_params);

}  // namespace strider::proto
