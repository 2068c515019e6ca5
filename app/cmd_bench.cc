// strider bench env: single-thread environment throughput, medians of repeated
// runs, with the share of each step spent outside b2World::Step.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <nlohmann/json.hpp>

#include "app/bench_flags.h"
#include "app/commands.h"
#include "app/local_workers.h"
#include "app/stop_signals.h"
#include "bench/cluster_bench.h"
#include "bench/env_bench.h"
#include "bench/hoard_bench.h"
#include "bench/load_bench.h"
#include "bench/median.h"
#include "coordinator/es_coordinator.h"
#include "metrics/exporter.h"
#include "metrics/listen_address.h"
#include "run/atomic_file.h"

namespace strider::app {
namespace {

struct BenchEnvOptions {
  double seconds = 2.0;  // stepping time per repetition
  int repetitions = 5;
};

void PrintRep(bool hardcore, const std::string& label, const bench::EnvBenchRep& r) {
  std::printf(
      "%-8s %-6s %8.0f steps/s | b2World::Step alone %8.0f steps/s | outside it %4.1f%% | "
      "%6.0f resets/s\n",
      hardcore ? "hardcore" : "normal", label.c_str(), r.steps_per_second,
      r.physics_steps_per_second, 100.0 * r.outside_physics, r.resets_per_second);
}

int RunEnv(const BenchEnvOptions& o) {
  std::printf("env throughput, one thread, random actions; %d repetitions of %.1f s each\n",
              o.repetitions, o.seconds);
  for (bool hardcore : {false, true}) {
    bench::EnvBenchOptions bo{hardcore, o.seconds, o.repetitions};
    const bench::EnvBenchReport r = bench::RunEnvBench(bo);
    for (size_t k = 0; k < r.reps.size(); ++k) {
      PrintRep(hardcore, "rep " + std::to_string(k + 1), r.reps[k]);
    }
    PrintRep(hardcore, "median", r.median);
    std::fflush(stdout);
  }
  return 0;
}

struct BenchClusterOptions {
  int generations = 8;  // per worker count; the first 2 are warm-up
  int population = config::EsConfig{}.population;
  int pairs_per_unit = config::EsConfig{}.pairs_per_unit;
  double env_seconds = 2.0;
  int repetitions = 3;
  std::string init_from;  // warm start, for generations as long as a trained policy's
  std::string out = "runs/bench-cluster";
};

// (a) and (c): ES generations with 1 and 2 local workers against the bare
// single-thread environment measured just before, in the same run.
double TotalSeconds(const std::vector<bench::GenerationFigures>& rows, size_t skip) {
  double t = 0;
  for (size_t g = skip; g < rows.size(); ++g) t += rows[g].generation_seconds;
  return t;
}

// Repetitions interleave the baseline and the cluster runs, so that the
// machine's drift affects both alike; each efficiency compares the same
// generations (2..G-1, the same episodes, since runs are deterministic).
int RunCluster(const BenchClusterOptions& o) {
  config::EsConfig config;
  config.generations = o.generations;
  config.population = o.population;
  config.pairs_per_unit = o.pairs_per_unit;
  config.eval_every = 0;
  config.checkpoint_every = 1000000;
  bench::EnvBenchOptions eo{false, o.env_seconds, 3};
  std::printf("bare environment, one thread, random actions: %.0f steps/s (median of 3)\n",
              bench::RunEnvBench(eo).median.steps_per_second);
  std::map<int, std::vector<double>> eff, sps, in, out;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    const auto base = bench::RunLocalBaseline(config, o.init_from);
    if (base.size() < 3) {
      std::fprintf(stderr, "strider bench cluster: cannot run the baseline (bad --init-from?)\n");
      return 1;
    }
    const double base_seconds = TotalSeconds(base, 2);
    for (int workers : {1, 2}) {
      coordinator::CoordinatorOptions co;
      co.config = config;
      co.server.init_from = o.init_from;
      const std::string dir = o.out + "/workers-" + std::to_string(workers);
      RunLocalCluster(co, dir, workers, {}, 5000, coordinator::RunEsCoordinator);
      const auto rows = bench::ReadGenerationFigures(dir, 0);
      const auto f = bench::MedianFigures({rows.begin() + 2, rows.end()});
      eff[workers].push_back(base_seconds / (workers * TotalSeconds(rows, 2)));
      sps[workers].push_back(f.steps_per_second);
      in[workers].push_back(f.bytes_in);
      out[workers].push_back(f.bytes_out);
      std::printf("  rep %d, %d worker(s): efficiency %5.1f%%\n", rep + 1, workers,
                  100.0 * eff[workers].back());
      std::fflush(stdout);
    }
  }
  for (int workers : {1, 2}) {
    std::printf(
        "%d worker(s): %8.0f env steps/s, efficiency %5.1f%% of %d x the one-thread "
        "baseline (median of %d) | wire per generation: in %.1f kB, out %.1f kB\n",
        workers, bench::Median(sps[workers]), 100.0 * bench::Median(eff[workers]), workers,
        o.repetitions, bench::Median(in[workers]) / 1e3, bench::Median(out[workers]) / 1e3);
  }
  return 0;
}

// --metrics-compare: `pairs` runs without /metrics and `pairs` with it (an
// endpoint on 127.0.0.1, not scraped), alternating in one sitting; the median
// over runs of each run's median busy time per generation.
int CompareMetrics(bench::CoordinatorBenchOptions o, int pairs) {
  auto address = metrics::ParseListenAddress("127.0.0.1:0", false);
  auto exporter = metrics::Exporter::Start(*address, "coordinator");
  if (!exporter.ok()) {
    std::fprintf(stderr, "strider bench coordinator: %s\n", exporter.status().message().c_str());
    return 1;
  }
  std::vector<double> busy[2], wall[2];
  int n = 0;
  for (int k = 0; k < 2 * pairs; ++k) {
    const int on = k % 2;
    o.metrics = on ? *exporter : nullptr;
    const auto f = bench::MedianFigures(bench::RunCoordinatorBench(o, &n));
    busy[on].push_back(1e3 * f.coordinator_busy_seconds);
    wall[on].push_back(1e3 * f.generation_seconds);
    std::fprintf(stderr, "run %d of %d (metrics %s): busy %.3f ms per generation\n", k + 1,
                 2 * pairs, on ? "on" : "off", busy[on].back());
  }
  const double off_ms = bench::Median(busy[0]), on_ms = bench::Median(busy[1]);
  // The sink alone: the last run's last metrics.jsonl row handed to /metrics.
  std::string last, line;
  for (std::ifstream rows(o.run_dir + "/metrics.jsonl"); std::getline(rows, line);) last = line;
  const auto row = nlohmann::ordered_json::parse(last, nullptr, false);
  std::vector<double> sink_us;
  for (int rep = 0; rep < 5 && !row.is_discarded(); ++rep) {
    constexpr int kRows = 10000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kRows; ++k) (*exporter)->Report(row);
    sink_us.push_back(
        1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kRows);
  }
  std::printf(
      "coordinator, population %d, %d parameters, %d instant fake workers, %d generations a "
      "run, %d runs each, alternating:\n  metrics off: busy %.3f ms per generation (median), "
      "generation %.3f ms\n  metrics on:  busy %.3f ms per generation (median), generation "
      "%.3f ms\n  difference: %+.3f ms per generation (%+.1f%%); the report row into /metrics "
      "alone: %.2f us (median of 5 x 10,000)\n",
      o.population, n, o.fake_workers, o.generations, pairs, off_ms, bench::Median(wall[0]), on_ms,
      bench::Median(wall[1]), on_ms - off_ms, 100.0 * (on_ms - off_ms) / std::max(off_ms, 1e-9),
      sink_us.empty() ? 0.0 : bench::Median(sink_us));
  return 0;
}

// (b): the coordinator's own time per generation with instant fake workers.
int RunCoordinator(const bench::CoordinatorBenchOptions& o, int metrics_pairs) {
  if (metrics_pairs > 0) return CompareMetrics(o, metrics_pairs);
  int n = 0;
  const auto rows = bench::RunCoordinatorBench(o, &n);
  const auto f = bench::MedianFigures(rows);
  std::printf(
      "coordinator, population %d, %d parameters, %d instant fake workers, %zu "
      "generations measured:\n  busy %.2f ms per generation (median), generation "
      "%.2f ms, busy share %.1f%% | wire per generation: in %.1f kB, out %.1f kB\n",
      o.population, n, o.fake_workers, rows.size(), 1e3 * f.coordinator_busy_seconds,
      1e3 * f.generation_seconds,
      100.0 * f.coordinator_busy_seconds / std::max(f.generation_seconds, 1e-9), f.bytes_in / 1e3,
      f.bytes_out / 1e3);
  return 0;
}

// `bench load --jsonl FILE`: the run's figures as one more line of FILE
// (rewritten atomically), numbers only, for scripts/bench_load_sweep.sh.
Status AppendLoadRow(const std::string& path, const bench::LoadBenchOptions& o,
                     const bench::LoadBenchReport& r) {
  const nlohmann::ordered_json row = {
      {"workers", o.workers},
      {"population", o.population},
      {"params", r.num_params},
      {"busy_ms", 1e3 * r.busy_seconds_median},
      {"wall_ms", 1e3 * r.generation_seconds_median},
      {"loop_cpu_ms", 1e3 * r.loop_cpu_seconds_median},
      {"peak_mb", static_cast<double>(r.peak_rss_kb) / 1024.0},
      {"cpu_s", r.cpu_seconds},
      {"bytes_per_gen", r.bytes_in_median + r.bytes_out_median},
      {"generations", r.generations_completed},
      {"full_generations", r.full_generations},
      {"sim_processes", r.sim_processes},
      {"relays", r.relays},
      {"relay_peak_mb", static_cast<double>(r.relay_peak_rss_kb) / 1024.0},
      {"problems", r.problems.size()}};
  std::ifstream in(path);
  std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return run::WriteFileAtomically(path, old + row.dump() + "\n");
}

// The coordinator as its own process under many simulated workers.
int RunLoad(bench::LoadBenchOptions o, const std::string& jsonl) {
  o.strider_binary = std::filesystem::read_symlink("/proc/self/exe").string();
  const auto r = bench::RunLoadBench(o);
  if (!r.ok()) {
    std::fprintf(stderr, "strider bench load: %s\n", r.status().message().c_str());
    return 1;
  }
  using ull = unsigned long long;
  const std::string full =
      r->full_generations > 0
          ? std::to_string(r->full_generations) + " generation(s) with all workers connected"
          : "all generations: never all " + std::to_string(o.workers) + " connected (at most " +
                std::to_string(r->most_workers) + "); run more --generations";
  const ull backups = r->units_sent - static_cast<ull>(r->units_per_generation) *
                                          static_cast<ull>(r->generations_completed);
  std::printf(
      "load: one coordinator process, %d simulated workers on %d threads, population %d "
      "(%d units of %d pairs), %d parameters, %d of %d generations completed\n"
      "  coordinator per generation (median of %s): busy %.1f ms, wall %.1f ms; its loop "
      "thread's CPU %.1f ms\n"
      "  coordinator peak RSS: %.1f MB; CPU (all its threads, start to end) %.2f s\n"
      "  per generation: messages in %.0f, out %.0f; bytes in %.2f MB, out %.2f MB (median)\n"
      "  units sent %llu (%llu of them backup copies), received %llu, answered %llu; "
      "rejected %llu, reassigned %llu\n",
      o.workers, o.threads, o.population, r->units_per_generation, o.pairs_per_unit, r->num_params,
      r->generations_completed, o.generations, full.c_str(), 1e3 * r->busy_seconds_median,
      1e3 * r->generation_seconds_median, 1e3 * r->loop_cpu_seconds_median,
      static_cast<double>(r->peak_rss_kb) / 1024.0, r->cpu_seconds, r->messages_in_per_generation,
      r->messages_out_per_generation, r->bytes_in_median / 1e6, r->bytes_out_median / 1e6,
      static_cast<ull>(r->units_sent), backups, static_cast<ull>(r->units_received),
      static_cast<ull>(r->results_sent), static_cast<ull>(r->rejected),
      static_cast<ull>(r->reassigned));
  if (r->sim_processes > 0) {
    std::printf("  simulated workers spread over %d `strider bench load-sim` processes\n",
                r->sim_processes);
  }
  if (r->relays > 0) {
    std::printf(
        "  through %d `strider relay` processes (the coordinator holds %d connections); the "
        "largest relay's peak RSS %.1f MB\n",
        r->relays, r->relays, static_cast<double>(r->relay_peak_rss_kb) / 1024.0);
  }
  for (const std::string& p : r->problems) std::printf("  DROPPED: %s\n", p.c_str());
  if (r->problems.empty()) std::printf("  nothing dropped\n");
  if (!jsonl.empty()) {
    if (Status s = AppendLoadRow(jsonl, o, *r); !s.ok()) {
      std::fprintf(stderr, "strider bench load: --jsonl: %s\n", s.message().c_str());
      return 1;
    }
  }
  return r->problems.empty() ? 0 : 1;
}

// `strider bench load --hoarders N`: hoarding peers beside honest workers.
int RunHoard(bench::HoardBenchOptions o) {
  o.strider_binary = std::filesystem::read_symlink("/proc/self/exe").string();
  const auto r = bench::RunHoardBench(o);
  if (!r.ok()) {
    std::fprintf(stderr, "strider bench load: %s\n", r.status().message().c_str());
    return 1;
  }
  std::printf(
      "hoarders: %d simulated peers that ask for %d units each and never answer, registered "
      "before %d honest worker process(es); population %d, %d generations, seed %llu; %d "
      "repetition(s), clean and hoarded alternating\n",
      o.hoarders, o.units_each, o.honest_workers, o.population, o.generations,
      static_cast<unsigned long long>(o.seed), o.repetitions);
  for (size_t k = 0; k < r->hoarded.size(); ++k) {
    const bench::HoardRun& c = r->clean[k];
    const bench::HoardRun& h = r->hoarded[k];
    std::printf(
        "  rep %zu: clean %.2f s, %.1f MB | hoarded %.2f s (%.2fx), %.1f MB; %d hoarders got %llu "
        "unit(s), %llu miss(es), %d left with no room\n",
        k + 1, c.seconds, static_cast<double>(c.peak_rss_kb) / 1024, h.seconds,
        h.seconds / std::max(c.seconds, 1e-9), static_cast<double>(h.peak_rss_kb) / 1024,
        h.hoarders_registered, static_cast<unsigned long long>(h.units_to_hoarders),
        static_cast<unsigned long long>(h.misses), h.no_room);
  }
  std::printf(
      "  median: clean %.2f s, hoarded %.2f s (%.2fx the clean run); coordinator peak RSS "
      "clean %.1f MB, hoarded %.1f MB; final parameters %s\n",
      r->clean_seconds, r->hoarded_seconds, r->hoarded_seconds / std::max(r->clean_seconds, 1e-9),
      r->clean_rss_mb, r->hoarded_rss_mb,
      r->identical ? "bit-identical to the clean run's" : "DIFFERENT");
  for (const std::string& p : r->problems) std::printf("  PROBLEM: %s\n", p.c_str());
  return r->problems.empty() ? 0 : 1;
}

}  // namespace

void RegisterBench(CLI::App& app, Commands& commands) {
  CLI::App* bench = app.add_subcommand("bench", "Measure throughput (figures are printed)");
  bench->require_subcommand(1);
  RegisterBenchA3c(bench, commands);
  RegisterBenchVerify(bench, commands);
  auto [env, opts] = commands.Add<BenchEnvOptions>(
      *bench, "env", "Single-thread environment steps/s (normal, hardcore), resets apart, medians",
      RunEnv);
  env->add_option("--seconds", opts->seconds, "Stepping time per repetition")
      ->check(CLI::PositiveNumber);
  AddRepetitionsFlag(env, &opts->repetitions);

  auto [cluster, copts] = commands.Add<BenchClusterOptions>(
      *bench, "cluster",
      "ES env steps/s with 1 and 2 local workers vs the bare environment; wire bytes", RunCluster);
  AddGenerationsFlag(cluster, &copts->generations, "Generations per worker count");
  AddPopulationFlag(cluster, &copts->population);
  cluster->add_option("--init-from", copts->init_from,
                      "Start from this checkpoint's policy (generations of a walking policy)");
  AddRepetitionsFlag(cluster, &copts->repetitions);
  cluster->add_option("--pairs-per-unit", copts->pairs_per_unit, "Antithetic pairs per work unit");
  AddBenchOutFlag(cluster, &copts->out, "Folder for the runs' metrics");

  auto bopts = std::make_shared<bench::CoordinatorBenchOptions>();
  CLI::App* coord = bench->add_subcommand(
      "coordinator", "Coordinator time per generation with instant fake workers");
  AddPopulationFlag(coord, &bopts->population);
  AddGenerationsFlag(coord, &bopts->generations, "Generations (first 2 are warm-up)");
  coord->add_option("--fake-workers", bopts->fake_workers, "Fake worker connections");
  AddBenchOutFlag(coord, &bopts->run_dir, "Run folder");
  auto metrics_pairs = std::make_shared<int>(0);
  coord
      ->add_option("--metrics-compare", *metrics_pairs,
                   "Runs this many times without /metrics and with it, alternating, and prints "
                   "both medians (0 = one run without)")
      ->check(CLI::Range(0, 100));
  commands.Set(coord, [bopts, metrics_pairs] { return RunCoordinator(*bopts, *metrics_pairs); });

  auto lopts = std::make_shared<bench::LoadBenchOptions>();
  CLI::App* load = bench->add_subcommand(
      "load", "A coordinator process against many simulated workers: time, memory, messages");
  load->add_option("--workers", lopts->workers, "Simulated worker connections")
      ->check(CLI::Range(1, 10000));
  load->add_option("--threads", lopts->threads, "Threads serving them")->check(CLI::Range(1, 64));
  AddPopulationFlag(load, &lopts->population);
  AddGenerationsFlag(load, &lopts->generations, "Generations (all measured)", 1);
  AddBenchOutFlag(load, &lopts->run_dir, "Run folder");
  load->add_option("--hidden", lopts->hidden,
                   "Hidden layer sizes of the policy, comma-separated (40,40: 2,804 parameters; "
                   "128,128: 20,228)")
      ->delimiter(',')
      ->check(CLI::Range(1, 4096));
  auto load_jsonl = std::make_shared<std::string>();
  load->add_option("--jsonl", *load_jsonl,
                   "Also append the figures as one JSON line to this file (for "
                   "scripts/bench_load_sweep.sh)");
  load->add_option("--relays", lopts->relays,
                   "`strider relay` processes between the simulated workers and the "
                   "coordinator (0 = none: every worker connects to it)")
      ->check(CLI::Range(0, 1000));
  load->add_option("--coordinator-nice", lopts->coordinator_nice,
                   "The coordinator's nice value: -10 gives it the cores before the simulators "
                   "and relays beside it, as on a host of its own (below 0 needs root)")
      ->check(CLI::Range(-20, 19));
  load->add_option("--sims-per-process", lopts->sims_per_process,
                   "Simulated workers per process; more run in child processes (0 = as many as "
                   "the open-file limit allows)")
      ->check(CLI::Range(0, 1000000));
  // --hoarders N: the hoarding benchmark instead (bench/hoard_bench.h), with
  // its own defaults for --population (128) and --generations (20).
  auto hopts = std::make_shared<bench::HoardBenchOptions>();
  load->add_option("--hoarders", hopts->hoarders,
                   "Instead: this many peers that take work and never answer, beside "
                   "--honest-workers real workers, against a clean run")
      ->check(CLI::Range(1, 100000));
  load->add_option("--units-each", hopts->units_each, "Hoarders: units each one asks for")
      ->check(CLI::Range(1, 1024));
  load->add_option("--honest-workers", hopts->honest_workers, "Hoarders: real worker processes")
      ->check(CLI::Range(1, 64));
  AddRepetitionsFlag(load, &hopts->repetitions,
                     "Hoarders: clean and hoarded runs each; medians are reported");
  commands.Set(load, [lopts, hopts, load, load_jsonl] {
    if (load->count("--hoarders") == 0) {
      return RunLoad(*lopts, *load_jsonl);
    }
    bench::HoardBenchOptions h = *hopts;
    h.threads = lopts->threads;
    if (load->count("--population") > 0) h.population = lopts->population;
    if (load->count("--generations") > 0) h.generations = lopts->generations;
    if (load->count("--out") > 0) h.run_dir = lopts->run_dir;
    return RunHoard(h);
  });

  // Hidden: one of `bench load`'s simulator processes; its counts go to --out.
  auto sopts = std::make_shared<bench::LoadSimOptions>();
  auto sim_out = std::make_shared<std::string>();
  CLI::App* sim = bench->add_subcommand("load-sim", "Simulated workers for `strider bench load`");
  sim->group("");
  sim->add_option("--endpoint", sopts->endpoint, "The coordinator's endpoint")->required();
  sim->add_option("--first", sopts->first, "Index of the first simulated worker")
      ->check(CLI::Range(0, 10000000));
  sim->add_option("--count", sopts->count, "Simulated workers")->check(CLI::Range(1, 1000000));
  sim->add_option("--threads", sopts->threads, "Threads")->check(CLI::Range(1, 64));
  sim->add_option("--timeout", sopts->timeout_seconds, "Seconds before giving up")
      ->check(CLI::Range(1, 86400));
  sim->add_option("--out", *sim_out, "JSON file for the counts")->required();
  commands.Set(sim, [sopts, sim_out] {
    const bench::SimCounts c = bench::RunLoadSims(*sopts, WatchStopSignals());
    if (Status s = run::WriteFileAtomically(*sim_out, bench::SimCountsJson(c) + "\n"); !s.ok()) {
      std::fprintf(stderr, "strider bench load-sim: %s\n", s.message().c_str());
      return 1;
    }
    if (!c.error.empty()) std::fprintf(stderr, "strider bench load-sim: %s\n", c.error.c_str());
    return c.error.empty() ? 0 : 3;
  });
}

}  // namespace strider::app
