// The ES coordinator: the generation loop, on the peer-serving loop of
// peer_server.h (the socket, HELLO, heartbeats, the run folder). Workers
// register with HELLO, ask for units, return scalar results; the
// coordinator reassigns the units of dead or stalled workers, drops stale,
// duplicate and invalid messages (counting each kind), updates once every
// pair is in, evaluates every K generations, and writes a metrics row per
// generation and checkpoints every K generations and when stopped.
#pragma once

#include <atomic>
#include <functional>
#include <optional>

#include "config/es_config.h"
#include "coordinator/run_outcome.h"
#include "coordinator/run_start.h"
#include "coordinator/server_options.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

using UnitReferee =
    std::function<wire::UnitResult(const config::EsConfig& config, const wire::WorkUnit& unit)>;

struct CoordinatorOptions {
  // Bind, run folder, resume, warm start (init_from: StartEsRun,
  // es_run_record.h), CURVE, /metrics.
  ServerOptions server{.run_dir = "runs/es"};
  config::EsConfig config;  // ignored on resume (the checkpoint's is used)
  // On resume: what the command's --config and flags ask of the checkpoint's
  // config (none given: nothing). Only its length, generations, may change.
  std::optional<ResumeRequest<config::EsConfig>> resume_request;
  // The first generation starts once this many workers have joined (0: at
  // once): a benchmark's figures then are those of all its workers.
  int wait_workers = 0;
  // Computes a unit as a worker would (a WorkUnit with its generation's
  // data): what settles a disagreement when config.verify > 0. Supplied by
  // app/ (the evaluator lives in worker/, which the coordinator does not
  // include); called from a thread of the coordinator's.
  UnitReferee referee;
};

// Runs until the configured generations are done or `stop` is set (then it
// checkpoints and returns; app/ sets it on SIGINT and SIGTERM). Installs no
// signal handlers and keeps no process state.
RunOutcome RunEsCoordinator(const CoordinatorOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::coordinator
