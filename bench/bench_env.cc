// Microbenchmarks of the environment: a whole step, its physics alone (the
// baseline every other figure is compared with), the lidar, a reset, and the
// terrain generator. Run: build/bench/bench_env --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <vector>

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

// Each thread steps its own `envs` walkers in turn (random actions, resets
// included): the pure C++ bound for the Python vector env's figures (issue
// 14: 32 envs on 2 threads against one env on one thread), with the cache
// effect of many worlds per core and the machine's two-thread scaling in it.
void StepManyEnvs(benchmark::State& state) {
  const auto envs = static_cast<size_t>(state.range(0));
  std::vector<BipedalWalker> walkers;
  std::vector<ScriptedPolicy> policies;
  std::vector<strider::env::Observation> obs;
  walkers.reserve(envs);
  for (size_t i = 0; i < envs; ++i) {
    walkers.emplace_back(strider::env::WalkerOptions{});
    policies.emplace_back(ScriptedPolicyKind::kRandom);
  }
  uint64_t seed = 1000 * static_cast<uint64_t>(state.thread_index());
  for (size_t i = 0; i < envs; ++i) {
    obs.push_back(walkers[i].Reset(seed));
    policies[i].Reset(seed++);
  }
  for (auto _ : state) {
    for (size_t i = 0; i < envs; ++i) {
      const auto r = *walkers[i].Step(policies[i].Act(obs[i]));
      obs[i] = r.obs;
      if (r.terminated || r.truncated) {
        obs[i] = walkers[i].Reset(seed);
        policies[i].Reset(seed++);
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(StepManyEnvs)->Arg(1)->Arg(16)->ArgName("envs")->Threads(1)->Threads(2)->UseRealTime();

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
