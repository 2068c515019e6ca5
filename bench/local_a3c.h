// One A3C learner and the parameter server's rules in one process, without
// sockets: push by push what a one-learner run does (a rollout on the
// server's current parameters, its gradient applied, the learner's
// observation statistics merged into the server's totals and their
// normaliser published back to the learner), without the run's learning-rate
// schedule, evaluations or checkpoints. For tests and the A3C benchmark's
// in-process baseline. It lives in bench/ because it joins the two sides
// (worker/ and coordinator/ never include each other).
#pragma once

#include <cstdint>
#include <vector>

#include "common/normalizer.h"
#include "config/a3c_config.h"
#include "coordinator/param_server.h"
#include "worker/a3c_learner.h"

namespace strider::bench {

class LocalA3c {
 public:
  // Learner 0 of `config`; the server starts from the model's
  // InitParams(config.seed) under RulesOf(config).
  explicit LocalA3c(const config::A3cConfig& config);

  struct StepResult {
    worker::RolloutResult rollout;
    coordinator::PushOutcome outcome;  // of its push
  };
  // One rollout and its push, then the normaliser published after it.
  StepResult Step();

  const worker::A3cLearner& learner() const { return learner_; }
  const coordinator::ParamServer& server() const { return server_; }

 private:
  worker::A3cLearner learner_;
  coordinator::ParamServer server_;
  common::ObsStats total_;
  common::ObsNormalizer norm_;
  std::vector<double> params_;  // the server's, as the learner takes them
  uint64_t seq_ = 0;
};

}  // namespace strider::bench
