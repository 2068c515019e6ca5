// Cluster benchmarks (`strider bench cluster`, `strider bench coordinator`):
//  (a) ES env steps/s with 1 and 2 local worker processes against the bare
//      single-thread environment measured in the same run (efficiency);
//  (b) the coordinator's own time per generation with instant fake workers
//      (real coordinator, real sockets, workers that answer at once);
//  (c) bytes on the wire per generation, by direction.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "config/es_config.h"
#include "metrics/exporter.h"

namespace strider::bench {

struct GenerationFigures {
  double steps_per_second = 0;
  double generation_seconds = 0;
  double coordinator_busy_seconds = 0;
  double bytes_in = 0;   // worker -> coordinator
  double bytes_out = 0;  // coordinator -> workers
};

// Reads RUN_DIR/metrics.jsonl, skipping the first `skip` generations (warm-up).
std::vector<GenerationFigures> ReadGenerationFigures(const std::string& run_dir, int skip);
GenerationFigures MedianFigures(const std::vector<GenerationFigures>& rows);

// The same generations as a cluster run of `config` would compute, in this
// thread with no transport at all (EsState + UnitEvaluator): the baseline the
// cluster's throughput is compared with, on exactly the same episodes.
// `init_from`: a checkpoint to warm-start from, or empty.
std::vector<GenerationFigures> RunLocalBaseline(const config::EsConfig& config,
                                                const std::string& init_from);

struct CoordinatorBenchOptions {
  int population = 256;
  std::vector<int> hidden = {100, 72};  // 24-100-72-4: 10,064 parameters
  int generations = 30;
  int fake_workers = 8;
  std::string run_dir = "runs/bench-coordinator";
  // The coordinator serves /metrics here (none: off), as --metrics-listen does.
  std::shared_ptr<metrics::Exporter> metrics;
};

// Runs a real coordinator in this process against `fake_workers` connections
// that answer every unit at once; returns the per-generation figures.
std::vector<GenerationFigures> RunCoordinatorBench(const CoordinatorBenchOptions& o,
                                                   int* num_params);

}  // namespace strider::bench
