#include "bench/local_a3c.h"

#include "common/policy_spec.h"

namespace strider::bench {

LocalA3c::LocalA3c(const config::A3cConfig& config)
    : learner_(config, 0),
      server_(learner_.model().InitParams(config.seed), coordinator::RulesOf(config)),
      total_(common::kPolicyObsSize),
      norm_(common::kPolicyObsSize) {}

LocalA3c::StepResult LocalA3c::Step() {
  params_.assign(server_.params().begin(), server_.params().end());
  StepResult p;
  p.rollout = learner_.Rollout(params_);
  p.outcome =
      server_.Apply(coordinator::Push{"local", ++seq_, server_.version(), p.rollout.gradient});
  total_.Merge(learner_.TakeObsStats());
  norm_.Update(total_);
  learner_.SetNormalizer(norm_.mean(), norm_.std());
  return p;
}

}  // namespace strider::bench
