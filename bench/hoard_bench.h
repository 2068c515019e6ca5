// `strider bench load --hoarders N`: the ES coordinator against peers that
// take work and never answer. The same run (a real coordinator process and
// `honest_workers` real worker processes) twice per repetition, in the same
// invocation: clean, then with N simulated hoarders registered before the
// honest workers start (each says HELLO, asks for `units_each` units, sends
// heartbeats and never answers). Measures each run's time from the honest
// workers' start to the coordinator's exit and the coordinator's peak RSS,
// counts the units the hoarders got, and checks that the final parameters
// are bit-identical to the clean run's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"

namespace strider::bench {

struct HoardBenchOptions {
  std::string strider_binary;  // the `strider` program that runs the coordinator and workers
  int hoarders = 1000;         // simulated peers that never answer
  int units_each = 2;          // work requests each hoarder sends
  int honest_workers = 2;      // real `strider worker` processes, one thread each
  int threads = 4;             // threads serving the hoarders
  int population = 128;        // the run's ES config (the rest are the defaults)
  int generations = 20;
  uint64_t seed = 1;
  int repetitions = 1;  // clean and hoarded runs alternate; medians are reported
  std::string run_dir = "runs/bench-hoard";
  int timeout_seconds = 600;  // per run; the coordinator is killed after this
};

struct HoardRun {
  double seconds = 0;    // from the honest workers' start to the coordinator's exit
  long peak_rss_kb = 0;  // the coordinator's
  int exit = -1;         // the coordinator's exit code
  std::string params;    // the final checkpoint's parameter bytes
  int hoarders_registered = 0;
  uint64_t units_to_hoarders = 0;  // work units the hoarders received
  uint64_t misses = 0;             // the coordinator's count of peers' misses
  int no_room = 0;                 // peers left with no room at the end
};

struct HoardBenchReport {
  std::vector<HoardRun> clean, hoarded;
  double clean_seconds = 0, hoarded_seconds = 0;  // medians
  double clean_rss_mb = 0, hoarded_rss_mb = 0;    // medians
  bool identical = false;             // every hoarded run's parameters equal the clean run's
  std::vector<std::string> problems;  // empty when every run finished, bit-identical
};

// Fails only if the benchmark could not run (no binary, no endpoint).
StatusOr<HoardBenchReport> RunHoardBench(const HoardBenchOptions& options);

}  // namespace strider::bench
