// strider bench env: single-thread environment throughput, medians of repeated
// runs, with the share of each step spent outside b2World::Step.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "bench/env_bench.h"

namespace strider::app {
namespace {

struct BenchEnvOptions {
  double seconds = 2.0;  // stepping time per repetition
  int repetitions = 5;
};

void PrintRep(bool hardcore, const std::string& label, const bench::EnvBenchRep& r) {
  std::printf("%-8s %-6s %8.0f steps/s | b2World::Step alone %8.0f steps/s | outside it %4.1f%% | "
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

}  // namespace

void RegisterBench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Measure throughput (figures are printed)");
  bench->require_subcommand(1);
  auto opts = std::make_shared<BenchEnvOptions>();
  CLI::App* env = bench->add_subcommand(
      "env", "Single-thread environment steps/s (normal, hardcore), resets apart, medians");
  env->add_option("--seconds", opts->seconds, "Stepping time per repetition")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  env->add_option("--repetitions", opts->repetitions, "Repetitions; medians are reported")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  env->callback([opts] { ExitCode() = RunEnv(*opts); });
}

}  // namespace strider::app
