// What drives a rendered episode: a scripted policy (zero, random, heuristic)
// or a trained one (MLP or LSTM, through common::PolicyRunner), one action per
// step, exactly as `strider rollout` and `strider evaluate` run them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/normalizer.h"
#include "common/policy_runner.h"
#include "config/es_config.h"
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

// A trained policy (the network `config` describes: MLP or LSTM) with its
// parameters and observation normaliser.
class TrainedEpisodePolicy : public EpisodePolicy {
 public:
  // Fails if `params` does not fit the network `config` implies.
  static StatusOr<std::unique_ptr<TrainedEpisodePolicy>> Create(std::string name,
                                                                const config::EsConfig& config,
                                                                std::vector<float> params,
                                                                common::ObsNormalizer normalizer);
  const std::string& name() const override { return name_; }
  void Reset(uint64_t seed) override;
  env::Action Act(const env::Observation& obs) override;

 private:
  TrainedEpisodePolicy(std::string name, const config::EsConfig& config, std::vector<float> params,
                       common::ObsNormalizer normalizer);

  std::string name_;
  std::vector<float> params_;         // borrowed by runner_
  common::ObsNormalizer normalizer_;  // borrowed by runner_
  common::PolicyRunner runner_;
  bool first_ = true;  // the next Act sees the reset observation
};

}  // namespace strider::render
