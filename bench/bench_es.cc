// Microbenchmarks of the ES coordinator's update: Philox blocks (Random123
// one at a time against eight at once with AVX2), the counter-based noise
// (per sample) and the whole gradient at the load target's size (50,000
// antithetic pairs, 2,804 parameters: population 100,000), on 1 and 2
// threads. Run: build/bench/bench_es --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <vector>

#include "common/es.h"
#include "common/noise.h"
#include "common/philox_lanes.h"

namespace {

using strider::common::NoiseSource;

void NoiseFill(benchmark::State& state) {
  const NoiseSource noise(7);
  std::vector<float> out(static_cast<size_t>(state.range(0)));
  uint64_t index = 0;
  for (auto _ : state) {
    noise.Fill(3, index++ & 0xffff, out.data(), out.size());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(NoiseFill)->Arg(2804)->Arg(20000);

// Eight Philox4x32-10 blocks: Random123 lane by lane (the baseline) and AVX2.
void PhiloxLanes(benchmark::State& state) {
  namespace pd = strider::common::philox_detail;
  const bool avx2 = state.range(0) != 0;
  if (avx2 && !pd::HaveAvx2()) {
    state.SkipWithError("this CPU has no AVX2");
    return;
  }
  strider::common::PhiloxLaneWords words;
  uint32_t first = 0;
  for (auto _ : state) {
    (avx2 ? pd::LanesAvx2 : pd::LanesScalar)(first, 1, 2, 0, 3, 4, &words);
    first += strider::common::kPhiloxLanes;
    benchmark::DoNotOptimize(words.w[0][0]);
  }
  state.SetItemsProcessed(state.iterations() * strider::common::kPhiloxLanes);
}
BENCHMARK(PhiloxLanes)->Arg(0)->Arg(1)->ArgName("avx2");

void Gradient(benchmark::State& state) {
  const NoiseSource noise(7);
  const auto pairs = static_cast<size_t>(state.range(0));
  std::vector<double> pos(pairs), neg(pairs);
  for (size_t i = 0; i < pairs; ++i) {
    pos[i] = static_cast<double>((i * 7919) % 1000);
    neg[i] = static_cast<double>((i * 104729) % 1000);
  }
  const std::vector<float> params(2804, 0.1f);
  const strider::common::EsOptions o{.threads = static_cast<int>(state.range(1))};
  for (auto _ : state) {
    benchmark::DoNotOptimize(strider::common::EsGradient(noise, 5, pos, neg, params, o));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * 2804);
}
BENCHMARK(Gradient)
    ->Args({50000, 1})
    ->Args({50000, 2})
    ->ArgNames({"pairs", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
