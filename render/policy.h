// What drives a rendered episode: a scripted policy (zero, random, heuristic)
// or a trained MLP (raw observation -> normaliser -> history stack -> MLP), one
// action per step, exactly as `strider rollout` and `strider evaluate` run them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/es_config.h"
#include "common/mlp.h"
#include "common/normalizer.h"
#include "common/status.h"
#include "env/history.h"
#include "env/scripted_policy.h"

namespace strider::render {

class EpisodePolicy {
 public:
  virtual ~EpisodePolicy() = default;
  virtual const std::string& name() const = 0;  // shown in the overlay
  // Starts an episode on environment seed `seed`.
  virtual void Reset(uint64_t seed) = 0;
  // The action for the next step given the latest observation (the reset
  // observation on the first call after Reset).
  virtual env::Action Act(const env::Observation& obs) = 0;
};

class ScriptedEpisodePolicy : public EpisodePolicy {
 public:
  explicit ScriptedEpisodePolicy(env::ScriptedPolicyKind kind)
      : name_(env::ScriptedPolicyName(kind)), policy_(kind) {}
  const std::string& name() const override { return name_; }
  void Reset(uint64_t seed) override { policy_.Reset(seed); }
  env::Action Act(const env::Observation& obs) override { return policy_.Act(obs); }

 private:
  std::string name_;
  env::ScriptedPolicy policy_;
};

class MlpEpisodePolicy : public EpisodePolicy {
 public:
  // Fails if `params` does not fit the network `config` implies.
  static StatusOr<std::unique_ptr<MlpEpisodePolicy>> Create(std::string name,
                                                            const common::EsConfig& config,
                                                            std::vector<float> params,
                                                            common::ObsNormalizer normalizer);
  const std::string& name() const override { return name_; }
  void Reset(uint64_t seed) override;
  env::Action Act(const env::Observation& obs) override;

 private:
  MlpEpisodePolicy(std::string name, const common::EsConfig& config, std::vector<float> params,
                   common::ObsNormalizer normalizer);

  std::string name_;
  common::Mlp mlp_;
  std::vector<float> params_;
  common::ObsNormalizer normalizer_;
  env::ObservationHistory history_;
  std::vector<float> action_;
  bool first_ = true;
};

}  // namespace strider::render
