// The A3C worker process: `learners` threads, each one learner (its own
// walkers) on its own DEALER connection to the parameter server. A learner
// registers (HELLO, algorithm A3C), pulls the parameters, then loops: one
// rollout on the parameters it holds, push the gradient with the rollout's
// observation sums and finished episodes, take the fresh parameters and
// normaliser the server answers with. It heartbeats, and when the server
// goes silent it reconnects with exponential back-off (a new socket, so the
// host name is resolved again) and registers again, keeping its walkers.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "proto/curve_keys.h"

namespace strider::worker {

struct A3cWorkerOptions {
  std::string connect = "tcp://127.0.0.1:5555";  // the parameter server's endpoint
  int learners = 1;                              // learner threads, one connection each
  std::string name;                              // for the server's logs; default host:pid
  int max_backoff_ms = 5000;                     // reconnect back-off ceiling
  int give_up_after_ms = 0;  // exit after this long without a server (0 = keep trying)
  // CURVE: this worker's key pair and the server's public key; none = plain TCP.
  std::optional<proto::CurveClientKeys> curve;
};

// Runs until the server says BYE (the run is over), `stop` is set (app/ sets
// it on SIGINT and SIGTERM), the server refuses it for good, or
// give_up_after_ms passes without a server. Returns the exit code.
int RunA3cWorker(const A3cWorkerOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::worker
