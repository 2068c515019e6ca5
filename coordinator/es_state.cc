#include "coordinator/es_state.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "common/es.h"
#include "common/es_seeds.h"
#include "common/policy_network.h"
#include "common/policy_spec.h"
#include "common/return_stats.h"
#include "env/observation.h"
#include "env/walker.h"
#include "proto/codec.h"
#include "proto/convert.h"

namespace strider::coordinator {
namespace {

constexpr int kEvalEpisodesPerUnit = 2;
constexpr int kObsDim = env::kObsSize;

int MaxSteps(const config::EsConfig& c) {
  return env::MaxEpisodeSteps({.hardcore = c.hardcore, .max_episode_steps = c.max_episode_steps});
}

}  // namespace

EsState::EsState(const config::EsConfig& config)
    : config_(config),
      noise_(config.seed),
      num_params_(common::PolicyNumParams(config)),
      // A seed apart from the noise's, so that the initial weights are not
      // perturbation 0 of generation 0 in disguise.
      params_(common::PolicyNetwork(config).InitParams(common::SplitMix64(config.seed))),
      adam_(num_params_, common::AdamOptions{.step_size = config.step_size}),
      obs_totals_(kObsDim),
      normalizer_(kObsDim) {
  ret_pos_.assign(num_episode_pairs(), 0);
  ret_neg_.assign(num_episode_pairs(), 0);
  steps_pos_.assign(num_episode_pairs(), 0);
  steps_neg_.assign(num_episode_pairs(), 0);
}

bool EsState::evaluates_this_generation() const {
  return config_.eval_every > 0 && (generation_ % static_cast<uint64_t>(config_.eval_every) == 0 ||
                                    generation_ + 1 == static_cast<uint64_t>(config_.generations));
}

void EsState::FillGenerationData(wire::GenerationData* out) const {
  out->set_generation(generation_);
  out->mutable_params()->Assign(params_.begin(), params_.end());
  out->mutable_obs_mean()->Assign(normalizer_.mean().begin(), normalizer_.mean().end());
  out->mutable_obs_std()->Assign(normalizer_.std().begin(), normalizer_.std().end());
  out->set_episode_step_cap(static_cast<uint32_t>(episode_step_cap_));
}

std::vector<UnitSpec> EsState::MakeUnits() const {
  std::vector<UnitSpec> units;
  const int pairs = num_episode_pairs();
  for (int first = 0; first < pairs; first += config_.pairs_per_unit) {
    UnitSpec u;
    u.id = units.size();
    u.kind = UnitKindTag::kTrain;
    for (int p = first; p < std::min(pairs, first + config_.pairs_per_unit); ++p) {
      u.items.push_back(static_cast<uint32_t>(p));
    }
    units.push_back(std::move(u));
  }
  if (evaluates_this_generation()) {
    for (int first = 0; first < config_.eval_episodes; first += kEvalEpisodesPerUnit) {
      UnitSpec u;
      u.id = units.size();
      u.kind = UnitKindTag::kEval;
      for (int j = first; j < std::min(config_.eval_episodes, first + kEvalEpisodesPerUnit); ++j) {
        u.items.push_back(static_cast<uint32_t>(j));
      }
      units.push_back(std::move(u));
    }
  }
  return units;
}

StatusOr<CheckedResult> EsState::CheckResult(const UnitSpec& unit,
                                             const wire::UnitResult& r) const {
  const size_t per_item = unit.kind == UnitKindTag::kTrain ? 2 : 1;
  if (static_cast<size_t>(r.outcomes_size()) != per_item * unit.items.size()) {
    return proto::Rejected(proto::Reject::kInvalid,
                           "unit " + std::to_string(unit.id) + " needs " +
                               std::to_string(per_item * unit.items.size()) + " outcomes, got " +
                               std::to_string(r.outcomes_size()));
  }
  const auto max_steps = static_cast<uint32_t>(MaxSteps(config_));
  CheckedResult checked;
  for (const auto& o : r.outcomes()) {
    if (!std::isfinite(o.ret()) || std::abs(o.ret()) > 1e6)
      return proto::Rejected(proto::Reject::kInvalid, "a return is not finite or absurd");
    if (o.steps() < 1 || o.steps() > max_steps)
      return proto::Rejected(proto::Reject::kInvalid, "a step count is out of range");
    checked.returns.push_back(o.ret());
    checked.steps.push_back(o.steps());
    checked.total_steps += o.steps();
  }
  if (unit.kind == UnitKindTag::kTrain) {
    auto stats = proto::FromWire(r.obs_stats(), kObsDim);
    if (!stats.ok()) return stats.status();
    if (stats->count > static_cast<double>(checked.total_steps))
      return proto::Rejected(proto::Reject::kInvalid, "more observations than steps");
    checked.obs_stats = std::move(*stats);
  }
  return checked;
}

void EsState::ClearUnitStats() {
  unit_stats_.clear();
  merged_.reset();
  stats_merged_ = 0;
}

void EsState::StoreResult(const UnitSpec& unit, const CheckedResult& r) {
  if (unit.kind == UnitKindTag::kTrain) {
    for (size_t k = 0; k < unit.items.size(); ++k) {
      const uint32_t p = unit.items[k];
      ret_pos_[p] = r.returns[2 * k];
      steps_pos_[p] = r.steps[2 * k];
      ret_neg_[p] = r.returns[2 * k + 1];
      steps_neg_[p] = r.steps[2 * k + 1];
    }
    if (unit.id < stats_merged_) return;  // merged already (a unit is stored once)
    if (unit_stats_.size() <= unit.id) unit_stats_.resize(unit.id + 1);
    unit_stats_[unit.id] = r.obs_stats;
    if (!merged_) merged_ = obs_totals_;
    for (; stats_merged_ < unit_stats_.size() && unit_stats_[stats_merged_]; ++stats_merged_) {
      merged_->Merge(*unit_stats_[stats_merged_]);
      unit_stats_[stats_merged_].reset();
    }
  } else {
    if (eval_returns_.size() < static_cast<size_t>(config_.eval_episodes)) {
      eval_returns_.assign(config_.eval_episodes, 0);
      eval_steps_.assign(config_.eval_episodes, 0);
    }
    for (size_t k = 0; k < unit.items.size(); ++k) {
      eval_returns_[unit.items[k]] = r.returns[k];
      eval_steps_[unit.items[k]] = r.steps[k];
    }
  }
}

GenerationStats EsState::Update() {
  GenerationStats s;
  s.generation = generation_;
  s.episode_step_cap = episode_step_cap_;
  const int pairs = num_pairs();
  const int terrains = config_.episodes_per_candidate;
  const int episode_pairs = num_episode_pairs();
  s.max_return = -INFINITY;
  s.min_return = INFINITY;
  double sum = 0;
  for (int q = 0; q < episode_pairs; ++q) {
    for (double r : {ret_pos_[q], ret_neg_[q]}) {
      sum += r;
      s.max_return = std::max(s.max_return, r);
      s.min_return = std::min(s.min_return, r);
    }
    s.train_steps += steps_pos_[q] + steps_neg_[q];
  }
  s.mean_return = sum / (2.0 * episode_pairs);
  if (!eval_returns_.empty()) {
    common::ReturnStats eval;
    for (size_t j = 0; j < eval_returns_.size(); ++j) {
      eval.Add(eval_returns_[j]);
      s.eval_steps += eval_steps_[j];
    }
    s.eval_return = eval.mean();
    s.eval_std = eval.std();
  }

  // A candidate's fitness: its mean over its terrains, summed in terrain
  // order (with one terrain, the return itself, bit for bit).
  std::vector<double> fit_pos(static_cast<size_t>(pairs)), fit_neg(static_cast<size_t>(pairs));
  for (int p = 0; p < pairs; ++p) {
    double pos = 0, neg = 0;
    for (int t = 0; t < terrains; ++t) {
      pos += ret_pos_[static_cast<size_t>(p * terrains + t)];
      neg += ret_neg_[static_cast<size_t>(p * terrains + t)];
    }
    fit_pos[static_cast<size_t>(p)] = pos / terrains;  // exact for one terrain
    fit_neg[static_cast<size_t>(p)] = neg / terrains;
  }
  const std::vector<double> grad = common::EsGradient(
      noise_, generation_, fit_pos, fit_neg, params_,
      common::EsOptions{.sigma = config_.sigma,
                        .l2_coeff = config_.l2_coeff,
                        .threads = static_cast<int>(std::thread::hardware_concurrency())});
  adam_.Step(grad, params_);

  if (merged_) {
    for (size_t k = stats_merged_; k < unit_stats_.size(); ++k) {  // in unit order
      if (unit_stats_[k]) merged_->Merge(*unit_stats_[k]);
    }
    obs_totals_ = std::move(*merged_);
  }
  ClearUnitStats();
  normalizer_.Update(obs_totals_);
  if (config_.adaptive_episode_cap) {
    episode_step_cap_ =
        static_cast<int>(2 * s.train_steps / (2 * static_cast<uint64_t>(episode_pairs)));
  }

  eval_returns_.clear();
  eval_steps_.clear();
  ++generation_;
  return s;
}

void EsState::SaveTo(wire::EsCheckpoint* c) const {
  proto::ToWire(config_, c->mutable_config());
  c->set_generation(generation_);
  c->mutable_params()->Assign(params_.begin(), params_.end());
  c->set_adam_t(adam_.t());
  c->mutable_adam_m()->Assign(adam_.m().begin(), adam_.m().end());
  c->mutable_adam_v()->Assign(adam_.v().begin(), adam_.v().end());
  proto::ToWire(obs_totals_, c->mutable_obs_totals());
  c->set_episode_step_cap(static_cast<uint32_t>(episode_step_cap_));
}

Status EsState::WarmStartFrom(const wire::EsCheckpoint& c) {
  const auto from = proto::FromWire(c.config());
  if (!from.ok()) return Status::CorruptData("warm-start checkpoint's " + from.status().message());
  for (float p : c.params()) {
    if (!(std::abs(p) <= common::kMaxAbsParam))
      return Status::CorruptData("warm-start parameters are not finite or beyond +-1e6");
  }
  const auto stats = proto::FromWire(c.obs_totals(), kObsDim);
  if (!stats.ok()) return Status::CorruptData("warm-start checkpoint " + stats.status().message());
  auto params = common::WarmStartParams(
      *from, std::vector<float>(c.params().begin(), c.params().end()), config_, params_);
  // Its kind kept: a network that does not fit is the caller's choice to
  // mend (kInvalidArgument), a parameter count that is not its network's a
  // damaged file (kCorruptData).
  if (!params.ok()) return params.status().Context("warm-start checkpoint");
  params_ = std::move(*params);
  obs_totals_ = *stats;
  ClearUnitStats();
  normalizer_.Update(obs_totals_);
  return Status::Ok();
}

Status EsState::RestoreFrom(const wire::EsCheckpoint& c) {
  const auto n = static_cast<int>(num_params_);
  if (c.params_size() != n || c.adam_m_size() != n || c.adam_v_size() != n) {
    return Status::CorruptData("checkpoint holds " + std::to_string(c.params_size()) +
                               " parameters, this config's " + "network has " + std::to_string(n));
  }
  for (float p : c.params()) {
    if (!(std::abs(p) <= common::kMaxAbsParam))
      return Status::CorruptData("checkpoint parameters are not finite or beyond +-1e6");
  }
  const auto stats = proto::FromWire(c.obs_totals(), kObsDim);
  if (!stats.ok()) return Status::CorruptData("checkpoint " + stats.status().message());
  if (Status s =
          adam_.Restore(c.adam_t(), std::vector<double>(c.adam_m().begin(), c.adam_m().end()),
                        std::vector<double>(c.adam_v().begin(), c.adam_v().end()));
      !s.ok()) {
    return Status::CorruptData("checkpoint optimizer state: " + s.message());
  }
  generation_ = c.generation();
  params_.assign(c.params().begin(), c.params().end());
  obs_totals_ = *stats;
  ClearUnitStats();
  normalizer_.Update(obs_totals_);
  episode_step_cap_ = static_cast<int>(c.episode_step_cap());
  return Status::Ok();
}

}  // namespace strider::coordinator
