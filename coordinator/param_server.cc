#include "coordinator/param_server.h"

#include <cmath>

namespace strider::coordinator {

ParamServerOptions RulesOf(const config::A3cConfig& c) {
  ParamServerOptions o;
  o.max_staleness = c.max_staleness;
  o.weighting = c.stale_inverse_weighting ? StaleWeighting::kInverse : StaleWeighting::kNone;
  o.max_grad_norm = c.max_grad_norm;
  o.optimizer.step_size = c.learning_rate;
  o.optimizer.rho = c.rmsprop_rho;
  o.optimizer.epsilon = c.rmsprop_epsilon;
  return o;
}

ParamServer::ParamServer(std::vector<float> params, ParamServerOptions options)
    : options_(options),
      params_(std::move(params)),
      optimizer_(static_cast<int>(params_.size()), options.optimizer),
      histogram_(static_cast<size_t>(options.max_staleness) + 2, 0) {}

PushOutcome ParamServer::Check(const Push& push) const {
  if (push.gradient.size() != params_.size() || push.version > version_) {
    return PushOutcome::kInvalid;
  }
  for (double g : push.gradient) {
    if (!std::isfinite(g)) return PushOutcome::kInvalid;
  }
  auto it = last_seq_.find(push.worker);
  if (push.seq <= (it == last_seq_.end() ? 0 : it->second)) return PushOutcome::kDuplicate;
  return PushOutcome::kApplied;
}

PushOutcome ParamServer::Apply(const Push& push, double step_scale) {
  auto outcome = [this](PushOutcome o) {
    ++outcomes_[static_cast<int>(o)];
    return o;
  };
  if (push.gradient.size() != params_.size() || push.version > version_) {
    return outcome(PushOutcome::kInvalid);
  }
  double norm_sq = 0;
  for (double g : push.gradient) {
    if (!std::isfinite(g)) return outcome(PushOutcome::kInvalid);
    norm_sq += g * g;
  }
  auto [it, inserted] = last_seq_.try_emplace(push.worker, 0);
  if (push.seq <= it->second) return outcome(PushOutcome::kDuplicate);
  it->second = push.seq;

  const uint64_t staleness = version_ - push.version;
  const auto bin = std::min<uint64_t>(staleness, static_cast<uint64_t>(options_.max_staleness) + 1);
  ++histogram_[bin];
  if (staleness > static_cast<uint64_t>(options_.max_staleness)) {
    return outcome(PushOutcome::kDroppedStale);
  }
  double scale = 1.0;
  const double norm = std::sqrt(norm_sq);
  if (options_.max_grad_norm > 0 && norm > options_.max_grad_norm) {
    scale = options_.max_grad_norm / norm;
  }
  if (options_.weighting == StaleWeighting::kInverse) {
    scale /= 1.0 + static_cast<double>(staleness);
  }
  if (scale == 1.0) {
    optimizer_.Step(push.gradient, params_, step_scale);
  } else {
    std::vector<double> g = push.gradient;
    for (double& x : g) x *= scale;
    optimizer_.Step(g, params_, step_scale);
  }
  ++version_;
  return outcome(PushOutcome::kApplied);
}

Status ParamServer::Restore(uint64_t version, std::vector<double> optimizer_state,
                            const std::vector<uint64_t>& histogram,
                            const std::vector<uint64_t>& counts) {
  if (histogram.size() != histogram_.size()) {
    return Status::CorruptData("the staleness histogram has " + std::to_string(histogram.size()) +
                               " bins, the configuration gives " +
                               std::to_string(histogram_.size()));
  }
  if (counts.size() != 4) return Status::CorruptData("the push counts must have 4 entries");
  common::RmsProp restored = optimizer_;
  if (Status s = restored.Restore(std::move(optimizer_state)); !s.ok()) return s;
  optimizer_ = std::move(restored);
  version_ = version;
  histogram_ = histogram;
  for (int k = 0; k < 4; ++k) outcomes_[k] = counts[static_cast<size_t>(k)];
  return Status::Ok();
}

}  // namespace strider::coordinator
