#include "worker/unit_evaluator.h"

#include <cmath>
#include <cstdint>

#include "common/es_seeds.h"
#include "common/policy_network.h"
#include "common/policy_spec.h"
#include "config/curriculum.h"
#include "proto/codec.h"
#include "proto/convert.h"

namespace strider::worker {

UnitEvaluator::UnitEvaluator(const config::EsConfig& config)
    : config_(config), noise_(config.seed), runner_(config) {
  eps_.resize(static_cast<size_t>(runner_.num_params()));
  perturbed_.resize(eps_.size());
}

wire::UnitResult UnitEvaluator::Evaluate(const wire::WorkUnit& unit,
                                         const PolicySnapshot& snapshot) {
  wire::UnitResult out;
  out.set_generation(unit.generation());
  out.set_unit_id(unit.unit_id());
  const float* theta = snapshot.params.data();
  if (unit.kind() == wire::EVAL) {
    runner_.set_terrain({});  // validation: always the true task
    for (uint32_t j : unit.items()) {
      const EpisodeOutcome o = runner_.Run(theta, snapshot, common::ValidationEnvSeed(j), 0,
                                           /*fall_penalty=*/true, nullptr);
      auto* w = out.add_outcomes();
      w->set_ret(o.ret);
      w->set_steps(static_cast<uint32_t>(o.steps));
    }
    return out;
  }
  common::ObsStats stats(common::kPolicyObsSize);
  const auto sigma = static_cast<float>(config_.sigma);
  const auto terrains = static_cast<uint32_t>(config_.episodes_per_candidate);
  uint32_t filled_pair = UINT32_MAX;
  for (uint32_t episode_pair : unit.items()) {
    const uint32_t pair = episode_pair / terrains, terrain = episode_pair % terrains;
    runner_.set_terrain(config::EsTrainingTerrain(config_, unit.generation(), pair));
    const bool fall_penalty = config::EsMixPair(config_, unit.generation(), pair)
                                  ? config_.mix_fall_penalty.value_or(config_.fall_penalty)
                                  : config_.fall_penalty;
    if (pair != filled_pair) {  // a unit's episode pairs of one pair share its noise
      noise_.Fill(unit.generation(), pair, eps_.data(), eps_.size());
      filled_pair = pair;
    }
    const uint64_t seed = common::TrainEnvSeed(config_.seed, unit.generation(), pair, terrain);
    for (int sign : {+1, -1}) {
      for (size_t k = 0; k < eps_.size(); ++k) {
        perturbed_[k] = theta[k] + static_cast<float>(sign) * sigma * eps_[k];
      }
      const EpisodeOutcome o =
          runner_.Run(perturbed_.data(), snapshot, seed, snapshot.episode_step_cap, fall_penalty,
                      &stats, config_.stall_steps, config_.stall_penalty);
      auto* w = out.add_outcomes();
      w->set_ret(o.ret);
      w->set_steps(static_cast<uint32_t>(o.steps));
    }
  }
  proto::ToWire(stats, out.mutable_obs_stats());
  return out;
}

PolicySnapshot SnapshotFromWire(const wire::GenerationData& d) {
  PolicySnapshot snap;
  snap.generation = d.generation();
  snap.params.assign(d.params().begin(), d.params().end());
  snap.normalizer.Set(std::vector<float>(d.obs_mean().begin(), d.obs_mean().end()),
                      std::vector<float>(d.obs_std().begin(), d.obs_std().end()));
  snap.episode_step_cap = static_cast<int>(d.episode_step_cap());
  return snap;
}

Status ValidateGenerationData(const wire::GenerationData& d, const config::EsConfig& config) {
  const int n = common::PolicyNumParams(config);
  if (d.params_size() != n) {
    return proto::Rejected(proto::Reject::kInvalid,
                           "generation data holds " + std::to_string(d.params_size()) +
                               " parameters, the config's network has " + std::to_string(n));
  }
  if (d.obs_mean_size() != common::kPolicyObsSize || d.obs_std_size() != common::kPolicyObsSize) {
    return proto::Rejected(proto::Reject::kInvalid,
                           "generation data's normaliser does not have 24 entries");
  }
  for (float p : d.params()) {
    if (!(std::abs(p) <= common::kMaxAbsParam))
      return proto::Rejected(proto::Reject::kInvalid,
                             "generation data's parameters are not finite or beyond +-1e6");
  }
  for (int k = 0; k < common::kPolicyObsSize; ++k) {
    if (!std::isfinite(d.obs_mean(k)) || !std::isfinite(d.obs_std(k)) || !(d.obs_std(k) > 0))
      return proto::Rejected(proto::Reject::kInvalid,
                             "generation data's normaliser is not finite or has a zero std");
  }
  return Status::Ok();
}

}  // namespace strider::worker
