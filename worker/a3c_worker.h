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

#include "base/status.h"
#include "worker/connection_options.h"

namespace strider::worker {

struct A3cWorkerOptions {
  ConnectionOptions connection;  // the parameter server's endpoint, name, back-off, CURVE
  int learners = 1;              // learner threads, one connection each
};

// Runs until the server says BYE (the run is over), `stop` is set (app/ sets
// it on SIGINT and SIGTERM), the server refuses it for good, or
// give_up_after_ms passes without a server. Returns Ok, or why it
// stopped (kInvalidArgument: refused; kUnavailable: gave up), which app/
// makes the exit code of.
Status RunA3cWorker(const A3cWorkerOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::worker
