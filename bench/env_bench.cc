#include "bench/env_bench.h"

#include "bench/median.h"

#include <algorithm>
#include <chrono>

#include "env/scripted_policy.h"
#include "env/walker.h"

namespace strider::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

EnvBenchRep RunRep(const EnvBenchOptions& o, uint64_t first_seed) {
  env::BipedalWalker walker(env::WalkerOptions{.hardcore = o.hardcore});
  env::ScriptedPolicy policy(env::ScriptedPolicyKind::kRandom);
  env::StepProfile profile;  // attached only while stepping: resets are timed apart
  EnvBenchRep rep;
  double step_seconds = 0, reset_seconds = 0;
  uint64_t seed = first_seed;
  while (step_seconds < o.seconds_per_rep) {
    walker.set_profile(nullptr);
    const auto r0 = Clock::now();
    env::Observation obs = walker.Reset(seed);
    reset_seconds += Seconds(Clock::now() - r0);
    policy.Reset(seed);
    ++seed;
    ++rep.resets;
    walker.set_profile(&profile);
    const auto s0 = Clock::now();
    for (;;) {  // policy time is included: four uniform draws per step
      const auto r = *walker.Step(policy.Act(obs));
      ++rep.steps;
      obs = r.obs;
      if (r.terminated || r.truncated) break;
    }
    step_seconds += Seconds(Clock::now() - s0);
  }
  rep.steps_per_second = static_cast<double>(rep.steps) / step_seconds;
  rep.resets_per_second = static_cast<double>(rep.resets) / reset_seconds;
  rep.outside_physics = 1.0 - profile.physics_seconds / step_seconds;
  rep.physics_steps_per_second = static_cast<double>(rep.steps) / profile.physics_seconds;
  return rep;
}

}  // namespace

EnvBenchReport RunEnvBench(const EnvBenchOptions& o) {
  EnvBenchReport report;
  std::vector<double> sps, rps, out, pps;
  for (int k = 0; k < o.repetitions; ++k) {
    report.reps.push_back(RunRep(o, 1000u * static_cast<uint64_t>(k)));
    sps.push_back(report.reps.back().steps_per_second);
    rps.push_back(report.reps.back().resets_per_second);
    out.push_back(report.reps.back().outside_physics);
    pps.push_back(report.reps.back().physics_steps_per_second);
  }
  report.median.steps_per_second = Median(sps);
  report.median.resets_per_second = Median(rps);
  report.median.outside_physics = Median(out);
  report.median.physics_steps_per_second = Median(pps);
  return report;
}

}  // namespace strider::bench
