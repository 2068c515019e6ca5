#include "worker/a3c_learner.h"

#include <cmath>

#include "common/es_seeds.h"

namespace strider::worker {
namespace {

common::ActorCriticShape Shape(const A3cOptions& o) {
  common::ActorCriticShape s;
  s.policy_hidden = o.hidden;
  s.value_hidden = o.hidden;
  return s;
}

}  // namespace

A3cLearner::A3cLearner(const A3cOptions& o, uint64_t learner_index)
    : options_(o),
      index_(learner_index),
      model_(Shape(o)),
      walker_(env::WalkerOptions{.hardcore = o.hardcore}),
      noise_(common::SplitMix64(o.seed ^ 0xa3c)),
      stats_(env::kObsSize),
      normalizer_(env::kObsSize) {
  StartEpisode();
}

void A3cLearner::StartEpisode() {
  const uint64_t seed = common::TrainEnvSeed(options_.seed, index_, episodes_++);
  obs_ = walker_.Reset(seed);
  episode_return_ = 0;
  episode_length_ = 0;
}

Eigen::RowVectorXd A3cLearner::Normalized(const env::Observation& obs) const {
  env::Observation n{};
  normalizer_.Apply(obs.data(), n.data());
  Eigen::RowVectorXd row(env::kObsSize);
  for (int k = 0; k < env::kObsSize; ++k) row(k) = n[k];
  return row;
}

RolloutResult A3cLearner::Rollout(const std::vector<double>& params) {
  const int n = options_.n_steps, a_dim = env::kActionSize;
  common::ActorCriticBatch batch;
  batch.obs.resize(n, env::kObsSize);
  batch.actions.resize(n, a_dim);
  std::vector<double> rewards(static_cast<size_t>(n)), values(static_cast<size_t>(n));
  std::vector<bool> dones(static_cast<size_t>(n));
  RolloutResult out;
  const int log_std = model_.policy_params();
  float eps[env::kActionSize];
  for (int t = 0; t < n; ++t) {
    stats_.Add(obs_.data());
    batch.obs.row(t) = Normalized(obs_);
    Eigen::MatrixXd mean;
    Eigen::VectorXd value;
    model_.Forward(params, batch.obs.row(t), &mean, &value);
    noise_.Fill(index_, steps_++, eps, a_dim);
    env::Action a{};
    for (int k = 0; k < a_dim; ++k) {
      const double sd = std::exp(params[static_cast<size_t>(log_std + k)]);
      batch.actions(t, k) = mean(0, k) + sd * eps[k];
      a[k] = batch.actions(t, k);
    }
    const auto r = walker_.Step(a);  // finite: mean and sd are finite for finite params
    values[static_cast<size_t>(t)] = value(0);
    rewards[static_cast<size_t>(t)] = options_.reward_scale * r->reward;
    episode_return_ += r->reward;
    ++episode_length_;
    dones[static_cast<size_t>(t)] = r->terminated || r->truncated;
    obs_ = r->obs;
    ++out.steps;
    if (dones[static_cast<size_t>(t)]) {
      out.finished_returns.push_back(episode_return_);
      out.finished_lengths.push_back(episode_length_);
      StartEpisode();
    }
  }
  Eigen::VectorXd last_value;
  model_.Forward(params, Normalized(obs_), nullptr, &last_value);
  common::Advantages adv =
      common::ComputeAdvantages(rewards, values, dones, last_value(0), options_.advantages);
  if (options_.normalize_advantages) common::NormalizeAdvantages(adv.advantages);
  batch.advantages = Eigen::Map<const Eigen::VectorXd>(adv.advantages.data(), n);
  batch.returns = Eigen::Map<const Eigen::VectorXd>(adv.returns.data(), n);
  out.loss = model_.LossAndGradient(params, batch, options_.loss, &out.gradient);
  normalizer_.Update(stats_);
  return out;
}

double A3cLearner::EvaluateDeterministic(const std::vector<double>& params,
                                         uint64_t env_seed) const {
  env::BipedalWalker walker(env::WalkerOptions{.hardcore = options_.hardcore});
  env::Observation obs = walker.Reset(env_seed);
  double ret = 0;
  for (;;) {
    Eigen::MatrixXd mean;
    model_.Forward(params, Normalized(obs), &mean, nullptr);
    const env::Action a{mean(0, 0), mean(0, 1), mean(0, 2), mean(0, 3)};
    const auto r = walker.Step(a);
    ret += r->reward;
    obs = r->obs;
    if (r->terminated || r->truncated) return ret;
  }
}

}  // namespace strider::worker
