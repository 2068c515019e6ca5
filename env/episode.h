// Runs whole episodes: reset on a seed, step until terminated or truncated.
#pragma once

#include <cstdint>
#include <functional>

#include "env/scripted_policy.h"
#include "env/walker.h"

namespace strider::env {

struct EpisodeResult {
  uint64_t seed = 0;
  int steps = 0;
  double ret = 0;  // rewards summed in step order from 0.0
  bool terminated = false;
  bool truncated = false;
  float final_hull_x = 0;
  uint64_t trajectory_hash = 0;  // TrajectoryHash of the reset observation and every step
};

// Called after each step with (action, result); may be empty.
using StepObserver = std::function<void(const Action&, const StepResult&)>;

EpisodeResult RunEpisode(BipedalWalker& walker, uint64_t seed, ScriptedPolicy& policy,
                         const StepObserver& observer = {});

}  // namespace strider::env
