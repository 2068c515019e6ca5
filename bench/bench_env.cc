// Microbenchmarks of the environment: a whole step, its physics alone (the
// baseline every other figure is compared with), the lidar, a reset, and the
// terrain generator. Run: build/bench/bench_env --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "env/lidar.h"
#include "env/scripted_policy.h"
#include "env/terrain.h"
#include "env/walker.h"

namespace {

using strider::env::BipedalWalker;
using strider::env::ScriptedPolicy;
using strider::env::ScriptedPolicyKind;

// Steps with random actions; resets (outside the timed region) when done.
void StepRandom(benchmark::State& state) {
  BipedalWalker walker({.hardcore = state.range(0) != 0});
  ScriptedPolicy policy(ScriptedPolicyKind::kRandom);
  uint64_t seed = 0;
  auto obs = walker.Reset(seed);
  policy.Reset(seed);
  for (auto _ : state) {
    const auto r = *walker.Step(policy.Act(obs));
    obs = r.obs;
    if (r.terminated || r.truncated) {
      state.PauseTiming();
      obs = walker.Reset(++seed);
      policy.Reset(seed);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(StepRandom)->Arg(0)->Arg(1)->ArgName("hardcore");

void Reset(benchmark::State& state) {
  BipedalWalker walker({.hardcore = state.range(0) != 0});
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(walker.Reset(seed++));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(Reset)->Arg(0)->Arg(1)->ArgName("hardcore");

void Lidar(benchmark::State& state) {
  BipedalWalker walker({.hardcore = true});
  walker.Reset(0);
  const auto hull = walker.body_states()[0];
  for (auto _ : state) benchmark::DoNotOptimize(walker.CastLidarFrom(hull.x, hull.y));
}
BENCHMARK(Lidar);

void GenerateTerrain(benchmark::State& state) {
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(strider::env::GenerateTerrain(seed++, true));
}
BENCHMARK(GenerateTerrain);

}  // namespace

BENCHMARK_MAIN();
