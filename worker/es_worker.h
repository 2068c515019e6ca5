// The ES worker process: one DEALER connection to the coordinator and
// `threads` evaluation threads, each owning its own environment and policy
// scratch space. It registers, asks for one unit per idle thread, rebuilds
// each pair's noise from (run seed, generation, pair), runs both antithetic
// episodes on the same environment seed and sends back only scalars: returns,
// step counts and observation sums. It heartbeats, and when the coordinator
// goes silent it reconnects with exponential back-off (re-resolving the host
// name) and registers again.
#pragma once

#include <atomic>

#include "base/status.h"
#include "worker/connection_options.h"

namespace strider::worker {

struct WorkerOptions {
  ConnectionOptions connection;  // the coordinator's endpoint, name, back-off, CURVE
  int threads = 1;               // evaluation threads
};

// Runs until the coordinator says BYE (the run is over), `stop` is set (app/
// sets it on SIGINT and SIGTERM; the worker says BYE), or give_up_after_ms
// passes without a coordinator. Returns Ok, or why it
// stopped (kInvalidArgument: refused; kUnavailable: gave up), which app/
// makes the exit code of.
Status RunEsWorker(const WorkerOptions& options, const std::atomic<bool>& stop);

}  // namespace strider::worker
