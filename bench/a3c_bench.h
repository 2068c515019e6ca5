// A3C benchmarks (`strider bench a3c-server`, `strider bench a3c`):
//  (a) the parameter server's round trips (one push answered by fresh
//      parameters) per second and their latency, with synthetic pushers at
//      the default model size: real server, real sockets, real RMSProp
//      updates, pushers that send a precomputed gradient at once;
//  (b) A3C env steps/s of real learner processes, read from a run's
//      metrics, against one learner with no transport in the same run.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "config/a3c_config.h"

namespace strider::bench {

struct A3cServerBenchOptions {
  int pushers = 4;      // synthetic pushers, one connection (and thread) each
  double seconds = 10;  // measured time (after a 1 s warm-up)
  std::vector<int> hidden = {64, 64};
  std::string run_dir = "runs/bench-a3c-server";
  // Called with the server's endpoint once it listens: starts real learners
  // alongside the pushers (the "while workers run" case), or nothing.
  std::function<void(const std::string& endpoint)> on_listening;
};

struct A3cServerBenchReport {
  int num_params = 0;
  uint64_t round_trips = 0;           // by the synthetic pushers, measured window
  double round_trips_per_second = 0;  // all pushers together
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  double server_pushes_per_second = 0;  // every push the server applied (pushers + learners)
};

A3cServerBenchReport RunA3cServerBench(const A3cServerBenchOptions& o);

// One learner stepping and updating in this thread with no transport (the
// learner and the parameter server's rules called directly) for `steps` env
// steps: the baseline an A3C cluster's throughput is compared with.
double A3cLocalBaselineStepsPerSecond(const config::A3cConfig& config, uint64_t steps);

// The env steps/s of a finished A3C run: total steps over the time from the
// first progress row to the last (the start-up excluded). A run too short for
// two rows (one every 2 s) gets its steps over its whole time, start-up
// included; 0 if it wrote no row.
double A3cRunStepsPerSecond(const std::string& run_dir);

}  // namespace strider::bench
