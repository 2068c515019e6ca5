// What the ES coordinator reports once per generation: the metrics.jsonl row
// (its keys and their order are what `strider plot` and `compare` and the
// tests read), the TensorBoard scalars and the console status line, made from
// the generation's figures. Pure: no files, no time.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "config/es_config.h"
#include "coordinator/es_state.h"
#include "coordinator/run_reporter.h"

namespace strider::coordinator {

struct EsGenerationFigures {
  GenerationStats stats;             // what the update computed
  uint64_t env_steps_total = 0;      // the run's, so far
  double steps_per_second = 0;       // this generation's env steps over its seconds
  int workers = 0;                   // connected
  int units_reassigned = 0;          // this generation
  int units_backed_up = 0;           // this generation
  uint64_t late_backup_results = 0;  // this session
  uint64_t bytes_in = 0;             // this generation's wire traffic
  uint64_t bytes_out = 0;
  double generation_seconds = 0;        // its wall time
  double coordinator_busy_seconds = 0;  // outside poll waits
  // The coordinator loop's thread's CPU time in the generation: its work
  // whether or not other processes took the cores meanwhile.
  double coordinator_cpu_seconds = 0;
  double elapsed_seconds = 0;                            // the run's, over all sessions
  nlohmann::ordered_json rejected, auth, peers, verify;  // the socket's, the peers', verification's
};

// The row and scalars of `f`; `config` gives the hardcore terrain key.
RunReport EsGenerationReport(const config::EsConfig& config, const EsGenerationFigures& f);
// The console status line of `f` (tests grep its format).
std::string EsGenerationLine(const EsGenerationFigures& f);

}  // namespace strider::coordinator
