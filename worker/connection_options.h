// How a worker process reaches its server: the connection options the ES
// worker (worker/es_worker.h) and the A3C worker (worker/a3c_worker.h) share,
// and that ServerLink (worker/server_link.h) uses.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "metrics/exporter.h"
#include "proto/curve_keys.h"

namespace strider::worker {

// How a worker reaches its server: the part of the ES worker's and the A3C
// worker's options that is the same for both.
struct ConnectionOptions {
  std::string connect = "tcp://127.0.0.1:5555";  // the coordinator's (parameter server's) endpoint
  std::string name;                              // in the server's logs; empty = host:pid
  int max_backoff_ms = 5000;                     // reconnect back-off ceiling
  // Exit after this long without reaching the server (0 = keep trying).
  int give_up_after_ms = 0;
  // CURVE: this worker's key pair and the server's public key
  // (proto/security.h); none = plain TCP.
  std::optional<proto::CurveClientKeys> curve;
  // Serves /metrics (--metrics-listen): the link's bytes and rejections, the
  // worker's units, pushes and env steps; none: off.
  std::shared_ptr<metrics::Exporter> metrics;
  // Refreshed on every turn of the connection loop (--health-file, for a
  // liveness probe: run/health_file.h); empty: none.
  std::string health_file;
};

}  // namespace strider::worker
