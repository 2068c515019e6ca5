// The ES coordinator: a ROUTER socket, the generation loop, the run folder.
// Workers register with HELLO, ask for units, return scalar results; the
// coordinator reassigns the units of dead or stalled workers, drops stale,
// duplicate and invalid messages (counting each kind), updates once every
// pair is in, evaluates every K generations, and writes a metrics row per
// generation and checkpoints every K generations and when stopped.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "common/es_config.h"
#include "coordinator/run_outcome.h"
#include "metrics/exporter.h"
#include "proto/curve_keys.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

using UnitReferee =
    std::function<wire::UnitResult(const common::EsConfig& config, const wire::WorkUnit& unit)>;

struct CoordinatorOptions {
  std::string bind = "tcp://127.0.0.1:5555";  // ZeroMQ endpoint to bind
  std::string run_dir = "runs/es";            // config, checkpoints/, metrics.jsonl
  bool resume = false;                        // continue from run_dir's latest checkpoint
  // With resume: if latest.pb is damaged, resume from the newest good
  // checkpoint with a warning (else refuse, naming it).
  bool fall_back = false;
  common::EsConfig config;  // ignored on resume (the checkpoint's is used)
  std::string init_from;    // checkpoint to warm-start from (new runs only)
  bool quiet = false;       // no status line per generation
  // CURVE: the coordinator's key pair and the workers' public keys it lets in
  // (proto/security.h). Without it, only a loopback bind is allowed, unless
  // `insecure`.
  std::optional<proto::CurveServerKeys> curve;
  bool insecure = false;  // allow a non-loopback bind without CURVE (trusted network)
  // The most peers held at once (0: what the open-file limit allows); a
  // HELLO beyond is refused, counted as "full" (coordinator/server_socket.h).
  int max_peers = 0;
  // Also bind this endpoint for relays (relay/relay.h; empty: none).
  std::string relay_bind;
  // The first generation starts once this many workers have joined (0: at
  // once): a benchmark's figures then are those of all its workers.
  int wait_workers = 0;
  // Called once the socket is bound, with the actual endpoint (a bind to
  // port * picks a free one): how `strider train` tells its workers.
  std::function<void(const std::string& endpoint)> on_listening;
  // Computes a unit as a worker would (a WorkUnit with its generation's
  // data): what settles a disagreement when config.verify > 0. Supplied by
  // app/ (the evaluator lives in worker/, which the coordinator does not
  // include); called from a thread of the coordinator's.
  UnitReferee referee;
  // Serves /metrics (--metrics-listen): the socket's counters and every
  // report row's numbers; none: off. Shared: app/ keeps it up until exit.
  std::shared_ptr<metrics::Exporter> metrics;
  // Refreshed on every turn of the main loop (--health-file, for a liveness
  // probe: run/health_file.h); empty: none.
  std::string health_file;
};

// Runs until the configured generations are done or `stop` is set (then it
// checkpoints and returns; app/ sets it on SIGINT and SIGTERM). Installs no
// signal handlers and keeps no process state.
RunOutcome RunEsCoordinator(const CoordinatorOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::coordinator
