#include "render/policy.h"

#include "common/policy_shape.h"

namespace strider::render {

StatusOr<std::unique_ptr<MlpEpisodePolicy>> MlpEpisodePolicy::Create(
    std::string name, const common::EsConfig& config, std::vector<float> params,
    common::ObsNormalizer normalizer) {
  const int want = common::Mlp(common::PolicyShape(config)).num_params();
  if (static_cast<int>(params.size()) != want) {
    return Status::Error("the policy has " + std::to_string(params.size()) +
                         " parameters but its network needs " + std::to_string(want) +
                         "; the checkpoint is damaged or from another version");
  }
  if (normalizer.dim() != common::kPolicyObsSize) {
    return Status::Error("the policy's observation normaliser has " +
                         std::to_string(normalizer.dim()) + " entries, not " +
                         std::to_string(common::kPolicyObsSize));
  }
  return std::unique_ptr<MlpEpisodePolicy>(
      new MlpEpisodePolicy(std::move(name), config, std::move(params), std::move(normalizer)));
}

MlpEpisodePolicy::MlpEpisodePolicy(std::string name, const common::EsConfig& config,
                                   std::vector<float> params, common::ObsNormalizer normalizer)
    : name_(std::move(name)),
      mlp_(common::PolicyShape(config)),
      params_(std::move(params)),
      normalizer_(std::move(normalizer)),
      history_(config.history),
      action_(common::kPolicyActionSize) {}

void MlpEpisodePolicy::Reset(uint64_t /*seed*/) { first_ = true; }

env::Action MlpEpisodePolicy::Act(const env::Observation& obs) {
  // As worker::EpisodeRunner: the reset observation starts the history, every
  // later one is pushed, then the network reads the stack.
  env::Observation n{};
  normalizer_.Apply(obs.data(), n.data());
  if (first_) {
    history_.Reset(n);
    first_ = false;
  } else {
    history_.Push(n);
  }
  mlp_.Forward(params_.data(), history_.stacked().data(), action_.data());
  return env::Action{action_[0], action_[1], action_[2], action_[3]};
}

}  // namespace strider::render
