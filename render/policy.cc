#include "render/policy.h"

#include "common/policy_spec.h"

namespace strider::render {

StatusOr<std::unique_ptr<TrainedEpisodePolicy>> TrainedEpisodePolicy::Create(
    std::string name, const config::EsConfig& config, std::vector<float> params,
    common::ObsNormalizer normalizer) {
  const int want = common::PolicyNumParams(config);
  if (static_cast<int>(params.size()) != want) {
    return Status::InvalidArgument("the policy has " + std::to_string(params.size()) +
                                   " parameters but its network needs " + std::to_string(want) +
                                   "; the checkpoint is damaged or from another version");
  }
  if (normalizer.dim() != common::kPolicyObsSize) {
    return Status::InvalidArgument("the policy's observation normaliser has " +
                                   std::to_string(normalizer.dim()) + " entries, not " +
                                   std::to_string(common::kPolicyObsSize));
  }
  return std::unique_ptr<TrainedEpisodePolicy>(
      new TrainedEpisodePolicy(std::move(name), config, std::move(params), std::move(normalizer)));
}

TrainedEpisodePolicy::TrainedEpisodePolicy(std::string name, const config::EsConfig& config,
                                           std::vector<float> params,
                                           common::ObsNormalizer normalizer)
    : name_(std::move(name)),
      params_(std::move(params)),
      normalizer_(std::move(normalizer)),
      runner_(config) {}

void TrainedEpisodePolicy::Reset(uint64_t /*seed*/) { first_ = true; }

env::Action TrainedEpisodePolicy::Act(const env::Observation& obs) {
  // As worker::EpisodeRunner: the reset observation starts the episode (the
  // history and the recurrent state), every later one continues it.
  const common::PolicyAction a =
      first_ ? runner_.Reset(params_.data(), normalizer_, obs.data()) : runner_.Act(obs.data());
  first_ = false;
  return env::Action{a[0], a[1], a[2], a[3]};
}

}  // namespace strider::render
