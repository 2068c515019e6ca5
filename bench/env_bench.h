// Single-thread environment throughput (`strider bench env`): steps/s with
// random actions, resets timed apart, and the share of a step spent outside
// b2World::Step (lidar, observation, reward, contact flags, motor setters).
#pragma once

#include <vector>

namespace strider::bench {

struct EnvBenchOptions {
  bool hardcore = false;
  double seconds_per_rep = 2.0;  // stepping time per repetition
  int repetitions = 5;           // the report quotes medians over these
};

struct EnvBenchRep {
  double steps_per_second = 0;          // user steps / time inside Step()
  double resets_per_second = 0;         // resets / time inside Reset()
  double outside_physics = 0;           // share of Step() time outside b2World::Step
  double physics_steps_per_second = 0;  // b2World::Step alone: the baseline
  long long steps = 0;
  long long resets = 0;
};

struct EnvBenchReport {
  std::vector<EnvBenchRep> reps;
  EnvBenchRep median;  // each field's median over reps
};

EnvBenchReport RunEnvBench(const EnvBenchOptions& options);

}  // namespace strider::bench
