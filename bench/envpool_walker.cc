// bench_envpool_walker: strider's BipedalWalker against EnvPool's, both on
// the same Box2D 2.3 sources (strider_box2d, pybox2d 2.3.10's), one thread,
// uniform random actions in [-1, 1] from the same generator, resets included,
// measured alternately (strider, EnvPool, strider, ...) so that a shared,
// noisy machine loads both alike; medians of steps/s.
//
// Built only with -DSTRIDER_ENVPOOL_DIR=<an EnvPool source tree> (its
// envpool/box2d/bipedal_walker_env.cc and utils.cc are compiled against
// stand-ins for envpool/core/env.h and OpenCV, bench/envpool_stubs/; nothing
// of EnvPool is in this repository): docs/benchmarks.md says how.
//   bench_envpool_walker [SECONDS_PER_REP] [REPETITIONS]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bench/median.h"
#include "env/walker.h"
#include "envpool/box2d/bipedal_walker_env.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// EnvPool's walker with its episode end readable (a protected member).
class EnvPoolWalker : public box2d::BipedalWalkerBox2dEnv {
 public:
  using BipedalWalkerBox2dEnv::BipedalWalkerBox2dEnv;
  bool done() const { return done_ || elapsed_step_ >= max_episode_steps_; }
};

struct Rep {
  long long steps = 0;
  double seconds = 0;
  double steps_per_second() const { return static_cast<double>(steps) / seconds; }
};

Rep RunStrider(bool hardcore, double seconds, std::mt19937& gen) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  strider::env::BipedalWalker walker({.hardcore = hardcore});
  Rep rep;
  const auto t0 = Clock::now();
  uint64_t seed = 0;
  while (Seconds(Clock::now() - t0) < seconds) {
    walker.Reset(seed++);
    for (;;) {
      const strider::env::Action a{u(gen), u(gen), u(gen), u(gen)};
      const auto r = *walker.Step(a);
      ++rep.steps;
      if (r.terminated || r.truncated) break;
    }
  }
  rep.seconds = Seconds(Clock::now() - t0);
  return rep;
}

Rep RunEnvPool(bool hardcore, double seconds, std::mt19937& gen) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  EnvPoolWalker walker(hardcore, hardcore ? 2000 : 1600);
  Rep rep;
  const auto t0 = Clock::now();
  while (Seconds(Clock::now() - t0) < seconds) {
    walker.BipedalWalkerReset(&gen);
    do {
      walker.BipedalWalkerStep(&gen, u(gen), u(gen), u(gen), u(gen));
      ++rep.steps;
    } while (!walker.done());
  }
  rep.seconds = Seconds(Clock::now() - t0);
  return rep;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  if (seconds <= 0 || reps < 1) {
    std::fprintf(stderr, "usage: bench_envpool_walker [SECONDS_PER_REP > 0] [REPETITIONS >= 1]\n");
    return 2;
  }
  std::printf("one thread, random actions, resets included; %d alternating repetitions of %.1f s\n",
              reps, seconds);
  for (const bool hardcore : {false, true}) {
    std::vector<double> ours, theirs;
    std::mt19937 gen(1);
    for (int k = 0; k < reps; ++k) {
      ours.push_back(RunStrider(hardcore, seconds, gen).steps_per_second());
      theirs.push_back(RunEnvPool(hardcore, seconds, gen).steps_per_second());
      std::fprintf(stderr, "  %s rep %d/%d: strider %.0f, EnvPool %.0f steps/s\n",
                   hardcore ? "hardcore" : "normal", k + 1, reps, ours.back(), theirs.back());
    }
    const double a = strider::bench::Median(ours), b = strider::bench::Median(theirs);
    std::printf("%-8s strider %8.0f steps/s | EnvPool %8.0f steps/s | strider / EnvPool %.3f\n",
                hardcore ? "hardcore" : "normal", a, b, a / b);
  }
  return 0;
}
