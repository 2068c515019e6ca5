// What the ES coordinator and the A3C parameter server are both told: where
// to listen and to whom, which run folder to write, how the run starts, and
// what to report outside it. Embedded as `server` in CoordinatorOptions
// (es_coordinator.h) and A3cServerOptions (a3c_server.h), which add the
// algorithm's config and hooks; read by the peer-serving loop
// (peer_server.h).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "metrics/exporter.h"
#include "proto/curve_keys.h"

namespace strider::coordinator {

struct ServerOptions {
  std::string bind = "tcp://127.0.0.1:5555";  // ZeroMQ endpoint to bind
  // config.toml, checkpoints/, metrics.jsonl, endpoint (ES: "runs/es", A3C:
  // "runs/a3c" by default).
  std::string run_dir = "";
  bool resume = false;  // continue from run_dir's latest checkpoint
  // With resume: if latest.pb is damaged, resume from the newest good
  // checkpoint with a warning (else refuse, naming it).
  bool fall_back = false;
  // A checkpoint to warm-start from (new runs only; empty: none). What it
  // gives the run is the algorithm's: CoordinatorOptions, A3cServerOptions.
  std::string init_from = "";
  bool quiet = false;  // no status line per report
  // CURVE: the server's key pair and the peers' public keys it lets in
  // (proto/security.h). Without it, only a loopback bind is allowed, unless
  // `insecure`.
  std::optional<proto::CurveServerKeys> curve = std::nullopt;
  bool insecure = false;  // allow a non-loopback bind without CURVE (trusted network)
  // The most peers held at once (0: what the open-file limit allows); a
  // HELLO beyond is refused, counted as "full" (peer_server.h).
  int max_peers = 0;
  // Also bind this endpoint for relays (relay/relay.h; empty: none).
  std::string relay_bind = "";
  // Called once the socket is bound, with the actual endpoint (a bind to
  // port * picks a free one): how `strider train` tells its workers.
  std::function<void(const std::string& endpoint)> on_listening = nullptr;
  // Serves /metrics (--metrics-listen): the socket's counters and every
  // report row's numbers; none: off. Shared: app/ keeps it up until exit.
  std::shared_ptr<metrics::Exporter> metrics = nullptr;
  // Refreshed on every turn of the main loop (--health-file, for a liveness
  // probe: run/health_file.h); empty: none.
  std::string health_file = "";
};

}  // namespace strider::coordinator
