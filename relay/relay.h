// A relay (`strider relay`): workers connect to it as to a coordinator, and
// it carries all their messages over one connection to the coordinator's
// relay endpoint (`strider coordinator --relay-bind`). The coordinator then
// holds one connection per relay instead of one per worker: libzmq keeps
// tens of kB for every connection, which at ten thousand workers is most of
// a coordinator's memory (docs/benchmarks.md). A relay reads no message: it
// checks frame counts and sizes (the wire limits), prefixes each worker's
// messages with the worker's identity here, and sends the coordinator's
// answers back to the worker they name. Everything else (run ids, HELLO,
// liveness, leases, the allowlist of worker keys when CURVE is on) stays
// end to end, between the coordinator and each worker, so the run's bits do
// not depend on which workers came through which relay.
//
//   RelayOptions o;  o.connect = "tcp://coordinator:5556";  o.front.bind = "tcp://0.0.0.0:5555";
//   return RunRelay(o, stop);   // until `stop`; 0, or 2 if it could not start
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "coordinator/server_socket.h"
#include "proto/curve_keys.h"

namespace strider::relay {

struct RelayOptions {
  std::string connect;  // the coordinator's relay endpoint
  // CURVE to the coordinator: this relay's key pair and the coordinator's
  // public key (its relay endpoint's allowlist must hold this relay's key).
  std::optional<proto::CurveClientKeys> upstream_curve;
  // The workers' side: bind, its CURVE (server keys and the workers' keys it
  // lets in), --insecure, and the heartbeat for its TCP keepalive.
  coordinator::ServerSocketOptions front;
  std::string endpoint_file;        // the bound endpoint is written here (empty: not)
  int64_t report_every_ms = 10000;  // a progress line this often
};

// What a relay has carried (its progress line, and tests).
struct RelayCounts {
  uint64_t up = 0, down = 0;  // messages to the coordinator, to workers
  uint64_t dropped_up = 0;    // the coordinator's connection could not take them
  uint64_t bad_frames = 0;    // from the coordinator, not [worker, header, body(, tail)]
};

// Runs until `stop` is set; 0, or 2 with the reason logged if it could not
// bind or connect.
int RunRelay(const RelayOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::relay
