// The A3C parameter server: a ROUTER socket on the same transport as the ES
// coordinator. Learners register with HELLO (algorithm A3C), pull the
// parameters, then push gradients; each push is applied on its own by the
// ParamServer's rules (versions, staleness bound and histogram, duplicates,
// clipping, RMSProp with the learning-rate decay) and answered with the
// current parameters and observation normaliser. The normaliser is built
// from every learner's observation sums, merged here in push order.
//
// It finds dead learners by heartbeat, evaluates the noise-free policy every
// eval_every_steps in a thread of its own (on a snapshot, while pushes go
// on), writes a metrics row every 2 s and one per evaluation, TensorBoard
// scalars, checkpoints every checkpoint_every_s and when stopped, and
// resumes from its latest checkpoint.
//
// Reproducibility: with one learner the run is a pure function of the config
// (the learner always computes on the version its last push produced); with
// several it depends on the order pushes arrive in, as A3C does.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "config/a3c_config.h"
#include "coordinator/run_outcome.h"
#include "coordinator/run_start.h"
#include "coordinator/server_options.h"

namespace strider::coordinator {

struct A3cEvalResult {
  double mean = 0, std = 0;
  uint64_t steps = 0;  // env steps the evaluation took
};

// Runs eval_episodes noise-free episodes of the policy (the mean network's
// parameters, common::Mlp layout) under the given normaliser. Called from the
// server's evaluation thread; supplied by app/ (the episode runner lives in
// worker/, which the coordinator does not depend on).
using A3cEvaluator = std::function<A3cEvalResult(
    const config::A3cConfig& config, const std::vector<float>& policy_params,
    const std::vector<float>& obs_mean, const std::vector<float>& obs_std)>;

struct A3cServerOptions {
  // Bind, run folder, resume, warm start, CURVE, /metrics. A warm start
  // (init_from, new runs only) begins from that checkpoint's parameters and
  // observation statistics with a fresh optimizer (StartA3cRun,
  // a3c_run_record.h); its network must be the config's.
  ServerOptions server{.run_dir = "runs/a3c"};
  config::A3cConfig config;  // ignored on resume (the checkpoint's is used)
  // On resume: what the command's --config and flags ask of the checkpoint's
  // config (none given: nothing). Only its length, total_steps, may change;
  // with lr_decay the rate then decays to 0 at the new length.
  std::optional<ResumeRequest<config::A3cConfig>> resume_request;
  A3cEvaluator evaluate;  // none: no evaluations
};

// Runs until total_steps env steps are done or `stop` is set (then it
// checkpoints and returns; app/ sets it on SIGINT and SIGTERM). Installs no
// signal handlers and keeps no process state.
RunOutcome RunA3cServer(const A3cServerOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::coordinator
