// The coordinator under load (`strider bench load`): one real coordinator,
// run as its own process, against many simulated workers, one DEALER
// connection each, served by a few threads of this process. A simulated
// worker behaves as an honest one (HELLO, two units in flight, heartbeats
// when idle) but answers every unit at once with synthetic, valid results:
// returns and step counts hashed from (generation, pair, sign), observation
// sums of plausible size. Measures the coordinator's time per generation,
// its peak memory (the child's VmHWM, read from /proc while it runs), and the
// messages and bytes per generation; checks that nothing was dropped.
//
// Each simulated worker costs this process two descriptors (its TCP
// connection and its socket's mailbox). When the open-file limit (raised to
// the hard limit first) does not hold them all, they are spread over child
// processes, `strider bench load-sim` (RunLoadSims), each reporting its
// counts in a JSON file. A limit still hit (the coordinator's peers, a
// child's descriptors) stops the benchmark with a message naming it.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"

namespace strider::bench {

struct LoadBenchOptions {
  std::string strider_binary;          // the `strider` program that runs the coordinator
  int workers = 200;                   // simulated worker connections
  int threads = 4;                     // threads serving them (workers split evenly)
  int population = 10000;              // episodes per generation: population/2 pairs
  int pairs_per_unit = 2;              // pairs per work unit
  int generations = 5;                 // generations to run (all are measured)
  std::vector<int> hidden = {40, 40};  // the policy network (2,804 parameters)
  std::string run_dir = "runs/bench-load";
  int timeout_seconds = 600;  // the coordinator is killed after this
  // Simulated workers per process (0: as many as the open-file limit allows);
  // beyond, they run in `strider bench load-sim` child processes.
  int sims_per_process = 0;
  // `strider relay` processes between the simulated workers and the
  // coordinator (0: none, every worker connects to it directly); the
  // workers spread evenly over them.
  int relays = 0;
  // The coordinator's nice value (0: as this process's): -10 gives it the
  // cores before the simulators and relays beside it, as a coordinator on
  // a host of its own has them. Below 0 needs root.
  int coordinator_nice = 0;
};

// What simulated workers counted (one thread's, one process's, or all).
struct SimCounts {
  uint64_t messages_in = 0, messages_out = 0, units = 0, results = 0, refused = 0;
  std::string error;  // a limit or socket error that stopped them, if any
  void Add(const SimCounts& o);
};

// `strider bench load-sim`: simulated workers first .. first + count - 1 of
// a benchmark, on `threads` threads of this process, against `endpoint`,
// until each has had its BYE, timeout_seconds passed or `stop` is set.
struct LoadSimOptions {
  std::string endpoint;
  int first = 0, count = 1, threads = 1;
  int timeout_seconds = 600;
};
SimCounts RunLoadSims(const LoadSimOptions& options, const std::atomic<bool>& stop);
// As the JSON file a load-sim child writes, and back (false: not such a file).
std::string SimCountsJson(const SimCounts& c);
bool ParseSimCounts(const std::string& json, SimCounts* c);

// How many simulated workers one process can serve within its open-file
// limit of `soft` descriptors.
int SimsWithin(uint64_t soft);

struct LoadBenchReport {
  int num_params = 0;
  int units_per_generation = 0;
  int generations_completed = 0;  // rows in metrics.jsonl
  // Generations run with all simulated workers connected (the medians are
  // over those, or over all if none), and the most connected at a row.
  int full_generations = 0;
  int most_workers = 0;
  double busy_seconds_median = 0;  // the coordinator's work per generation
  // Its loop thread's CPU time per generation: the same work, not inflated
  // when other processes (simulators, relays) take the cores meanwhile.
  double loop_cpu_seconds_median = 0;
  double generation_seconds_median = 0;  // wall time per generation
  long peak_rss_kb = 0;                  // the coordinator process's peak resident memory
  // The coordinator process's CPU time (user + system, all its threads, start
  // to end): steadier than busy time on a shared machine.
  double cpu_seconds = 0;
  double bytes_in_median = 0;              // per generation, workers -> coordinator
  double bytes_out_median = 0;             // per generation, coordinator -> workers
  double messages_in_per_generation = 0;   // all messages the simulated workers sent / generations
  double messages_out_per_generation = 0;  // all messages they received / generations
  uint64_t units_sent = 0;      // work units the coordinator reports (units + backup copies)
  uint64_t units_received = 0;  // work units the simulated workers received
  uint64_t results_sent = 0;    // unit results they sent
  uint64_t rejected = 0;        // messages the coordinator rejected, all kinds
  uint64_t reassigned = 0;      // units given to another worker (lease or death)
  uint64_t late_copies = 0;     // slower copies of backed-up units (expected, not dropped)
  uint64_t refused_by_coordinator = 0;  // REJECTs the simulated workers received
  int sim_processes = 0;                // child processes serving simulated workers (0: this one)
  int relays = 0;                       // relay processes between them and the coordinator
  long relay_peak_rss_kb = 0;           // the largest relay's peak resident memory
  int coordinator_exit = -1;
  // What went wrong, if anything: empty when every generation completed,
  // every unit sent was received and answered, and nothing was rejected,
  // reassigned or refused.
  std::vector<std::string> problems;
};

// Fails if the benchmark could not run (no binary, no endpoint) or hit a
// limit (descriptors, sockets): the error names the limit and what to do.
// With relays, the coordinator's memory is its own, the relays' apart.
StatusOr<LoadBenchReport> RunLoadBench(const LoadBenchOptions& options);

}  // namespace strider::bench
