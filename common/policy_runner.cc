#include "common/policy_runner.h"

#include <algorithm>
#include <cassert>

namespace strider::common {

PolicyRunner::PolicyRunner(const PolicySpec& config)
    : network_(config),
      transform_(config.obs_transform),
      history_(config.history),
      state_(static_cast<size_t>(network_.state_size()), 0.0f) {}

PolicyAction PolicyRunner::Reset(const float* params, const ObsNormalizer& normalizer,
                                 const float* obs) {
  assert(normalizer.dim() == kPolicyObsSize);
  params_ = params;
  normalizer_ = &normalizer;
  std::fill(state_.begin(), state_.end(), 0.0f);
  TransformObs(transform_, normalizer, obs, transformed_.data());
  history_.Reset(transformed_.data());
  return Forward();
}

PolicyAction PolicyRunner::Act(const float* obs) {
  assert(params_ != nullptr);
  TransformObs(transform_, *normalizer_, obs, transformed_.data());
  history_.Push(transformed_.data());
  return Forward();
}

PolicyAction PolicyRunner::Forward() {
  PolicyAction a;
  network_.Step(params_, history_.stacked().data(), state_.data(), a.data());
  return a;
}

}  // namespace strider::common
