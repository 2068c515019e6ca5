#include "worker/a3c_learner.h"

#include <algorithm>
#include <cmath>

#include "common/advantages.h"
#include "common/es_seeds.h"
#include "common/obs_transform.h"
#include "config/a3c_shape.h"
#include "config/curriculum.h"

namespace strider::worker {
namespace {

// Pushes `normed` (the transformed observation) into h (an episode's first observation restarts it,
// as in ES's runner) and writes the stacked input to row r of `rows`.
void Stack(common::ObservationHistory& h, bool restart, const env::Observation& normed,
           Eigen::MatrixXd* rows, int r) {
  if (restart) {
    h.Reset(normed.data());
  } else {
    h.Push(normed.data());
  }
  const std::vector<float>& s = h.stacked();
  for (int k = 0; k < h.size(); ++k) (*rows)(r, k) = s[static_cast<size_t>(k)];
}

}  // namespace

struct A3cLearner::Env {
  Env(bool hardcore, int stacked)
      : walker(env::WalkerOptions{.hardcore = hardcore}), history(stacked) {}
  env::BipedalWalker walker;
  env::Observation obs{};              // raw: the next step's
  common::ObservationHistory history;  // transformed: the inputs of the episode's steps so far
  bool fresh = true;                   // obs is the episode's reset observation
  double episode_return = 0;           // true reward
  int episode_length = 0;
  double discounted = 0;  // of the true reward, for the reward scaling
};

A3cLearner::A3cLearner(const config::A3cConfig& c, uint64_t learner_index)
    : config_(c),
      index_(learner_index),
      model_(config::A3cShape(c)),
      noise_(common::SplitMix64(c.seed ^ 0xa3c)),
      stats_(env::kObsSize),
      normalizer_(env::kObsSize),
      state_(common::LstmState::Zero(c.envs_per_learner, model_.state_size())) {
  for (int k = 0; k < c.envs_per_learner; ++k) {
    envs_.push_back(std::make_unique<Env>(c.hardcore, c.history));
    StartEpisode(*envs_.back());
  }
}

A3cLearner::~A3cLearner() = default;

void A3cLearner::StartEpisode(Env& e) {
  // steps_ counts steps of all the walkers together: env steps / walkers.
  e.walker.set_terrain_options(config::A3cTrainingTerrain(
      config_, steps_ * static_cast<uint64_t>(config_.envs_per_learner)));
  e.obs = e.walker.Reset(common::TrainEnvSeed(config_.seed, index_, episodes_++));
  e.fresh = true;
  e.episode_return = 0;
  e.episode_length = 0;
  e.discounted = 0;
}

void A3cLearner::Transform(const float* obs, float* out) const {
  common::TransformObs(config_.obs_transform, normalizer_, obs, out);
}

void A3cLearner::SetNormalizer(std::vector<float> mean, std::vector<float> std) {
  normalizer_.Set(std::move(mean), std::move(std));
}

common::ObsStats A3cLearner::TakeObsStats() {
  common::ObsStats out(env::kObsSize);
  std::swap(out, stats_);
  return out;
}

double A3cLearner::ScaleReward(Env& e, double reward) {
  if (config_.env_reward_clip > 0) {
    reward = std::clamp(reward, -config_.env_reward_clip, config_.env_reward_clip);
  }
  if (!config_.normalize_rewards) return reward;
  e.discounted = e.discounted * config_.gamma + reward;
  // One-sample update of the running mean and variance.
  const double delta = e.discounted - ret_mean_;
  const double total = ret_count_ + 1;
  ret_mean_ += delta / total;
  const double m2 = ret_var_ * ret_count_ + delta * delta * ret_count_ / total;
  ret_var_ = m2 / total;
  ret_count_ = total;
  const double r = reward / std::sqrt(ret_var_ + 1e-8);
  return std::clamp(r, -config_.reward_clip, config_.reward_clip);
}

RolloutResult A3cLearner::Rollout(const std::vector<double>& params) {
  const int n = config_.n_steps, e_count = static_cast<int>(envs_.size());
  const int a_dim = env::kActionSize, rows = n * e_count, in_dim = model_.shape().obs_dim;
  RolloutResult out;
  // Row (env e, step t) at e * n + t, so each environment's steps are contiguous.
  common::ActorCriticBatch& batch = out.batch;
  batch.obs.resize(rows, in_dim);
  batch.actions.resize(rows, a_dim);
  batch.steps = n;
  batch.ends.assign(static_cast<size_t>(rows), false);
  batch.initial = state_;  // constants of the recurrent gradient
  std::vector<double> rewards(static_cast<size_t>(rows)), values(static_cast<size_t>(rows));
  const int log_std = model_.policy_params();
  double sd[env::kActionSize];
  // Clamped, so that any finite parameters give finite actions.
  for (int k = 0; k < a_dim; ++k) {
    sd[k] = std::exp(std::clamp(params[static_cast<size_t>(log_std + k)], -20.0, 2.0));
  }
  std::vector<float> eps(static_cast<size_t>(e_count * a_dim));
  Eigen::MatrixXd step_obs(e_count, in_dim), mean, cut(1, in_dim);
  Eigen::VectorXd value, final_value;
  env::Observation normed{};
  for (int t = 0; t < n; ++t) {
    for (int e = 0; e < e_count; ++e) {
      Env& env = *envs_[static_cast<size_t>(e)];
      stats_.Add(env.obs.data());
      Transform(env.obs.data(), normed.data());
      Stack(env.history, env.fresh, normed, &step_obs, e);
      env.fresh = false;
    }
    model_.Step(params, step_obs, &state_, &mean, &value);
    noise_.Fill(index_, steps_++, eps.data(), eps.size());
    for (int e = 0; e < e_count; ++e) {
      Env& env = *envs_[static_cast<size_t>(e)];
      const int row = e * n + t;
      batch.obs.row(row) = step_obs.row(e);
      env::Action a{};
      for (int k = 0; k < a_dim; ++k) {
        batch.actions(row, k) = mean(e, k) + sd[k] * eps[static_cast<size_t>(e * a_dim + k)];
        a[static_cast<size_t>(k)] = batch.actions(row, k);
      }
      const auto r = env.walker.Step(a);  // finite: bounded mean, clamped sd
      values[static_cast<size_t>(row)] = value(e);
      double reward = ScaleReward(env, r->reward);
      env.episode_return += r->reward;
      ++env.episode_length;
      ++out.steps;
      const bool done = r->terminated || r->truncated;
      batch.ends[static_cast<size_t>(row)] = done;
      if (r->truncated && !r->terminated) {
        // A time limit is not an end: bootstrap from the value of the state it
        // cut at (the episode's input history and LSTM state carried on to it).
        Transform(r->obs.data(), normed.data());
        common::ObservationHistory h = env.history;
        Stack(h, false, normed, &cut, 0);
        common::LstmState s{state_.h.row(e), state_.c.row(e)};
        model_.Step(params, cut, &s, nullptr, &final_value);
        reward += config_.gamma * final_value(0);
      }
      rewards[static_cast<size_t>(row)] = reward;
      env.obs = r->obs;
      if (done) {
        out.finished_returns.push_back(env.episode_return);
        out.finished_lengths.push_back(env.episode_length);
        StartEpisode(env);
        state_.h.row(e).setZero();
        state_.c.row(e).setZero();
      }
    }
  }
  // Bootstrap values of the states after the last step (the carried state
  // stays as it is for the next rollout), then GAE per environment.
  for (int e = 0; e < e_count; ++e) {
    const Env& env = *envs_[static_cast<size_t>(e)];
    Transform(env.obs.data(), normed.data());
    common::ObservationHistory h = env.history;
    Stack(h, env.fresh, normed, &step_obs, e);
  }
  common::LstmState after = state_;
  model_.Step(params, step_obs, &after, nullptr, &final_value);
  batch.advantages.resize(rows);
  batch.returns.resize(rows);
  const common::AdvantageOptions ao{.gamma = config_.gamma, .lambda = config_.gae_lambda};
  std::vector<double> adv_all(static_cast<size_t>(rows));
  const std::vector<bool>& dones = batch.ends;
  for (int e = 0; e < e_count; ++e) {
    const auto b = static_cast<size_t>(e * n), end = b + static_cast<size_t>(n);
    const common::Advantages adv = common::ComputeAdvantages(
        {rewards.begin() + b, rewards.begin() + end}, {values.begin() + b, values.begin() + end},
        {dones.begin() + b, dones.begin() + end}, final_value(e), ao);
    for (int t = 0; t < n; ++t) {
      adv_all[b + static_cast<size_t>(t)] = adv.advantages[static_cast<size_t>(t)];
      batch.returns(e * n + t) = adv.returns[static_cast<size_t>(t)];
    }
  }
  if (config_.normalize_advantages) common::NormalizeAdvantages(adv_all);
  batch.advantages = Eigen::Map<const Eigen::VectorXd>(adv_all.data(), rows);
  const common::ActorCriticLossOptions lo{.value_coeff = config_.value_coeff,
                                          .entropy_coeff = config_.entropy_coeff};
  out.loss = model_.LossAndGradient(params, batch, lo, &out.gradient);
  return out;
}

double A3cLearner::EvaluateDeterministic(const std::vector<double>& params, uint64_t env_seed,
                                         std::vector<env::Action>* actions) const {
  env::BipedalWalker walker(env::WalkerOptions{.hardcore = config_.hardcore});
  env::Observation obs = walker.Reset(env_seed), normed{};
  common::ObservationHistory history(config_.history);
  common::LstmState state = common::LstmState::Zero(1, model_.state_size());
  Eigen::MatrixXd row(1, model_.shape().obs_dim), mean;
  double ret = 0;
  for (bool first = true;; first = false) {
    Transform(obs.data(), normed.data());
    Stack(history, first, normed, &row, 0);
    model_.Step(params, row, &state, &mean, nullptr);
    const env::Action a{mean(0, 0), mean(0, 1), mean(0, 2), mean(0, 3)};
    if (actions != nullptr) actions->push_back(a);
    const auto r = walker.Step(a);
    ret += r->reward;
    obs = r->obs;
    if (r->terminated || r->truncated) return ret;
  }
}

}  // namespace strider::worker
