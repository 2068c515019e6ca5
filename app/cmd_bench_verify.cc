// strider bench verify: the cost of verified results (the config's verify):
// the same ES run with 2 local workers at verify 0, 0.25 and 1, repetitions
// interleaved so that the machine's drift affects every share alike; medians
// of the time per generation (after 2 warm-up generations) and of env steps
// per second, against verify 0 in the same invocation. The final parameters
// of every run must be the same: verification changes what is computed
// twice, never the result.
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "app/bench_flags.h"
#include "app/commands.h"
#include "app/local_workers.h"
#include "app/unit_referee.h"
#include "bench/cluster_bench.h"
#include "bench/median.h"
#include "coordinator/es_coordinator.h"
#include "run/run_files.h"

namespace strider::app {
namespace {

struct BenchVerifyOptions {
  int generations = 8;  // per run; the first 2 are warm-up
  int population = config::EsConfig{}.population;
  int workers = 2;
  int repetitions = 3;
  std::string out = "runs/bench-verify";
};

std::string ParamBytes(const std::string& dir) {
  auto c = run::LoadCheckpoint(dir);
  if (!c.ok()) return "";
  return std::string(reinterpret_cast<const char*>(c->params().data()),
                     sizeof(float) * static_cast<size_t>(c->params_size()));
}

int RunVerify(const BenchVerifyOptions& o) {
  spdlog::set_level(
      spdlog::level::warn);  // the in-process coordinator's lines would bury the table
  const std::vector<double> shares = {0, 0.25, 1};
  std::printf(
      "verify: ES, population %d, %d generations (2 warm-up), %d local workers, %d "
      "repetition(s) of verify %s\n",
      o.population, o.generations, o.workers, o.repetitions, "0, 0.25, 1 interleaved");
  std::map<double, std::vector<double>> seconds, sps;
  std::string reference;
  bool identical = true;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    for (double share : shares) {
      coordinator::CoordinatorOptions co;
      co.config.generations = o.generations;
      co.config.population = o.population;
      co.config.eval_every = 0;
      co.config.checkpoint_every = 1000000;
      co.config.verify = share;
      co.referee = MakeUnitReferee();
      const std::string dir = o.out + "/verify-" + std::to_string(share);
      RunLocalCluster(co, dir, o.workers, {}, 5000, coordinator::RunEsCoordinator);
      const auto rows = bench::ReadGenerationFigures(dir, 2);
      double total = 0;
      for (const auto& r : rows) total += r.generation_seconds;
      seconds[share].push_back(rows.empty() ? 0 : total / static_cast<double>(rows.size()));
      sps[share].push_back(bench::MedianFigures(rows).steps_per_second);
      const std::string params = ParamBytes(dir);
      if (reference.empty()) reference = params;
      identical = identical && !params.empty() && params == reference;
      std::printf("  rep %d, verify %.2f: %.3f s per generation\n", rep + 1, share,
                  seconds[share].back());
      std::fflush(stdout);
    }
  }
  const double base = bench::Median(seconds[0]);
  for (double share : shares) {
    const double s = bench::Median(seconds[share]);
    std::printf(
        "verify %.2f: %.3f s per generation (median), %.2fx verify 0, %8.0f env steps/s "
        "(useful ones: the second copies, %.0f%% of the work, are not counted)\n",
        share, s, s / std::max(base, 1e-9), bench::Median(sps[share]),
        100.0 * share / (1.0 + share));
  }
  std::printf("final parameters: %s\n",
              identical ? "bit-identical at every share" : "DIFFERENT (a bug)");
  return identical ? 0 : 1;
}

}  // namespace

void RegisterBenchVerify(CLI::App* bench, Commands& commands) {
  auto [cmd, o] = commands.Add<BenchVerifyOptions>(
      *bench, "verify",
      "The cost of verified results: ES at verify 0, 0.25 and 1 with local workers", RunVerify);
  AddGenerationsFlag(cmd, &o->generations, "Generations per run (first 2 are warm-up)");
  AddPopulationFlag(cmd, &o->population);
  cmd->add_option("--workers", o->workers, "Local worker processes")->check(CLI::Range(2, 64));
  AddRepetitionsFlag(cmd, &o->repetitions);
  AddBenchOutFlag(cmd, &o->out, "Folder for the runs");
}

}  // namespace strider::app
