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
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/a3c_config.h"
#include "coordinator/run_outcome.h"
#include "metrics/exporter.h"
#include "proto/curve_keys.h"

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
    const common::A3cConfig& config, const std::vector<float>& policy_params,
    const std::vector<float>& obs_mean, const std::vector<float>& obs_std)>;

struct A3cServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  std::string run_dir = "runs/a3c";
  bool resume = false;  // continue from run_dir's latest checkpoint
  // With resume: if latest.pb is damaged, resume from the newest good
  // checkpoint with a warning (else refuse, naming it).
  bool fall_back = false;
  common::A3cConfig config;  // ignored on resume (the checkpoint's is used)
  // Warm start (new runs only): begin from this A3C checkpoint's parameters
  // (policy, log-std and value network) and observation statistics, with a
  // fresh optimizer; its network must be the config's.
  std::string init_from;
  bool quiet = false;     // no status line
  A3cEvaluator evaluate;  // none: no evaluations
  // CURVE: the server's key pair and the learners' public keys it lets in
  // (proto/security.h). Without it, only a loopback bind is allowed, unless
  // `insecure`.
  std::optional<proto::CurveServerKeys> curve;
  bool insecure = false;
  // The most peers held at once (0: what the open-file limit allows); a
  // HELLO beyond is refused, counted as "full" (coordinator/server_socket.h).
  int max_peers = 0;
  // Also bind this endpoint for relays (relay/relay.h; empty: none).
  std::string relay_bind;
  // Called once the socket is bound, with the actual endpoint.
  std::function<void(const std::string& endpoint)> on_listening;
  // Serves /metrics (--metrics-listen): the socket's counters and every
  // report row's numbers; none: off. Shared: app/ keeps it up until exit.
  std::shared_ptr<metrics::Exporter> metrics;
  // Refreshed on every turn of the main loop (--health-file, for a liveness
  // probe: run/health_file.h); empty: none.
  std::string health_file;
};

// Runs until total_steps env steps are done or `stop` is set (then it
// checkpoints and returns; app/ sets it on SIGINT and SIGTERM). Installs no
// signal handlers and keeps no process state.
RunOutcome RunA3cServer(const A3cServerOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::coordinator
