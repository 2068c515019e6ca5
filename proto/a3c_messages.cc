#include "proto/a3c_messages.h"

#include <cmath>

#include "common/policy_spec.h"
#include "proto/codec.h"
#include "proto/convert.h"

namespace strider::proto {

StatusOr<common::ObsStats> ValidateA3cPush(const config::A3cConfig& c, int num_params,
                                           const wire::A3cPush& push) {
  const uint64_t max_steps =
      static_cast<uint64_t>(c.envs_per_learner) * static_cast<uint64_t>(c.n_steps);
  if (push.gradient_size() != num_params) {
    return Rejected(Reject::kInvalid, "gradient has " + std::to_string(push.gradient_size()) +
                                          " entries, expected " + std::to_string(num_params));
  }
  for (float g : push.gradient()) {
    if (!(std::abs(g) <= kMaxAbsGradient)) {
      return Rejected(Reject::kInvalid, "a gradient entry is not finite or beyond +-1e6");
    }
  }
  if (push.steps() == 0 || push.steps() > max_steps) {
    return Rejected(Reject::kInvalid, "steps " + std::to_string(push.steps()) + " outside [1, " +
                                          std::to_string(max_steps) + "]");
  }
  auto stats = FromWire(push.obs_stats(), common::kPolicyObsSize);
  if (!stats.ok()) return stats.status();
  if (stats->count != static_cast<double>(push.steps())) {
    return Rejected(Reject::kInvalid, "observation count differs from the steps");
  }
  if (push.episodes_size() > static_cast<int>(max_steps)) {
    return Rejected(Reject::kInvalid, "more episodes than steps");
  }
  for (const auto& e : push.episodes()) {
    if (!std::isfinite(e.ret()) || e.steps() == 0 || e.steps() > 100000) {
      return Rejected(Reject::kInvalid, "an episode outcome is not finite or has no steps");
    }
  }
  return stats;
}

Status ValidateA3cParams(const wire::A3cParams& p, int num_params) {
  if (p.params_size() != num_params) {
    return Rejected(Reject::kInvalid, "parameters have " + std::to_string(p.params_size()) +
                                          " entries, expected " + std::to_string(num_params));
  }
  for (float x : p.params()) {
    if (!std::isfinite(x) || std::abs(x) > common::kMaxAbsParam) {
      return Rejected(Reject::kInvalid, std::string("a parameter is not finite or beyond +-1e6"));
    }
  }
  if (p.obs_mean_size() != common::kPolicyObsSize || p.obs_std_size() != common::kPolicyObsSize) {
    return Rejected(Reject::kInvalid,
                    std::string("the normaliser does not have 24 means and stds"));
  }
  for (int k = 0; k < common::kPolicyObsSize; ++k) {
    if (!std::isfinite(p.obs_mean(k)) || !std::isfinite(p.obs_std(k)) || !(p.obs_std(k) > 0)) {
      return Rejected(
          Reject::kInvalid,
          std::string("the normaliser has a non-finite mean or a std that is not positive"));
    }
  }
  return Status::Ok();
}

}  // namespace strider::proto
