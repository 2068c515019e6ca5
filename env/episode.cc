#include "env/episode.h"

#include "env/trajectory_hash.h"

namespace strider::env {

EpisodeResult RunEpisode(BipedalWalker& walker, uint64_t seed, ScriptedPolicy& policy,
                         const StepObserver& observer) {
  EpisodeResult out;
  out.seed = seed;
  Observation obs = walker.Reset(seed);
  policy.Reset(seed);
  TrajectoryHash hash;
  hash.Add(obs);
  while (true) {
    const Action a = policy.Act(obs);
    // Scripted actions are always finite, so Step cannot fail here.
    const StepResult r = *walker.Step(a);
    if (observer) observer(a, r);
    hash.Add(r);
    ++out.steps;
    out.ret += r.reward;
    obs = r.obs;
    if (r.terminated || r.truncated) {
      out.terminated = r.terminated;
      out.truncated = r.truncated;
      break;
    }
  }
  out.final_hull_x = walker.body_states()[0].x;
  out.trajectory_hash = hash.value();
  return out;
}

}  // namespace strider::env
