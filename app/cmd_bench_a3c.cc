// strider bench a3c-server / bench a3c: the A3C benchmarks (bench/a3c_bench.h).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "app/bench_flags.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/local_workers.h"
#include "bench/a3c_bench.h"
#include "bench/median.h"
#include "coordinator/a3c_server.h"
#include "run/config_file.h"

namespace strider::app {
namespace {

struct ServerBenchOptions {
  bench::A3cServerBenchOptions bench;
  int learners = 0;  // real learner processes alongside the pushers
  int repetitions = 3;
};

int RunServerBench(const ServerBenchOptions& o) {
  std::vector<double> rts, p50, p99, mx, pps;
  int params = 0;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    bench::A3cServerBenchOptions bo = o.bench;
    bo.run_dir = o.bench.run_dir + "/rep-" + std::to_string(rep + 1);
    std::filesystem::remove_all(bo.run_dir);
    LocalWorkers local;
    if (o.learners > 0) {
      bo.on_listening = [&](const std::string& ep) {
        local.Start(ep, o.learners, 1, {"--algo", "a3c"});
      };
    }
    const bench::A3cServerBenchReport r = bench::RunA3cServerBench(bo);
    local.Reap(0);
    params = r.num_params;
    rts.push_back(r.round_trips_per_second);
    p50.push_back(r.p50_ms);
    p99.push_back(r.p99_ms);
    mx.push_back(r.max_ms);
    pps.push_back(r.server_pushes_per_second);
    std::printf(
        "  rep %d: %8.0f round trips/s, p50 %.3f ms, p99 %.3f ms, max %.2f ms (%llu), "
        "server applies %.0f pushes/s\n",
        rep + 1, r.round_trips_per_second, r.p50_ms, r.p99_ms, r.max_ms,
        static_cast<unsigned long long>(r.round_trips), r.server_pushes_per_second);
    std::fflush(stdout);
  }
  std::printf(
      "A3C parameter server, %d parameters, %d synthetic pushers, %d learner process(es) "
      "alongside: %.0f round trips/s (push + fresh parameters), p50 %.3f ms, p99 %.3f ms "
      "(medians of %d x %.0f s)\n",
      params, o.bench.pushers, o.learners, bench::Median(rts), bench::Median(p50),
      bench::Median(p99), o.repetitions, o.bench.seconds);
  return 0;
}

struct ThroughputOptions {
  uint64_t steps = 400000;  // env steps per cluster run
  int repetitions = 3;
  std::string out = "runs/bench-a3c";
  std::string config_file;     // an A3C config to measure (e.g. policy = "lstm"); empty = defaults
  bool baseline_only = false;  // only the one learner without transport
};

// Interleaved repetitions: the one-learner baseline with no transport, then
// 1 and 2 learner processes against a real server.
int RunThroughput(const ThroughputOptions& o) {
  config::A3cConfig config;
  if (!o.config_file.empty()) {
    auto loaded = run::LoadConfigFile<config::A3cConfig>(o.config_file, config);
    if (!loaded.ok()) {
      return Fail("bench a3c", loaded.status());
    }
    config = *loaded;
  }
  config.total_steps = o.steps;
  config.eval_every_steps = 0;
  config.checkpoint_every_s = 1000000;
  std::map<int, std::vector<double>> sps, eff;
  std::vector<double> base;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    base.push_back(bench::A3cLocalBaselineStepsPerSecond(config, o.steps / 2));
    std::printf("  rep %d: one learner, no transport: %.0f steps/s\n", rep + 1, base.back());
    std::fflush(stdout);
    if (o.baseline_only) continue;
    for (int workers : {1, 2}) {
      coordinator::A3cServerOptions so;
      so.config = config;
      const std::string dir = o.out + "/workers-" + std::to_string(workers);
      RunLocalCluster(so, dir, workers, {"--algo", "a3c"}, 5000, coordinator::RunA3cServer);
      sps[workers].push_back(bench::A3cRunStepsPerSecond(dir));
      eff[workers].push_back(sps[workers].back() / (workers * base.back()));
      std::printf("  rep %d, %d worker(s): %.0f steps/s, efficiency %5.1f%%\n", rep + 1, workers,
                  sps[workers].back(), 100.0 * eff[workers].back());
      std::fflush(stdout);
    }
  }
  std::printf("one learner without transport: %.0f env steps/s (median of %d)\n",
              bench::Median(base), o.repetitions);
  for (int workers : {1, 2}) {
    if (o.baseline_only) break;
    std::printf(
        "%d A3C worker(s): %8.0f env steps/s, efficiency %5.1f%% of %d x the baseline "
        "(median of %d)\n",
        workers, bench::Median(sps[workers]), 100.0 * bench::Median(eff[workers]), workers,
        o.repetitions);
  }
  return 0;
}

}  // namespace

void RegisterBenchA3c(CLI::App* bench, Commands& commands) {
  auto [server, so] = commands.Add<ServerBenchOptions>(
      *bench, "a3c-server",
      "A3C parameter server: round trips/s (push + fresh parameters) and their latency with "
      "synthetic pushers at the default model size",
      RunServerBench);
  server->add_option("--pushers", so->bench.pushers, "Synthetic pushers (one connection each)")
      ->check(CLI::Range(1, 256));
  server->add_option("--seconds", so->bench.seconds, "Measured seconds per repetition")
      ->check(CLI::PositiveNumber);
  server
      ->add_option("--learners", so->learners,
                   "Real A3C learner processes running alongside the pushers")
      ->check(CLI::Range(0, 64));
  AddRepetitionsFlag(server, &so->repetitions);
  AddBenchOutFlag(server, &so->bench.run_dir, "Run folder");

  auto [a3c, to] = commands.Add<ThroughputOptions>(
      *bench, "a3c",
      "A3C env steps/s with 1 and 2 learner processes against one learner in-process",
      RunThroughput);
  a3c->add_option("--steps", to->steps, "Env steps per run");
  AddRepetitionsFlag(a3c, &to->repetitions);
  AddBenchOutFlag(a3c, &to->out, "Folder of the runs");
  a3c->add_option("--config", to->config_file,
                  "A3C config file to measure (keys of config/a3c_config.h); default: defaults");
  a3c->add_flag("--baseline-only", to->baseline_only,
                "Only the one learner without transport (no cluster runs)");
}

}  // namespace strider::app
