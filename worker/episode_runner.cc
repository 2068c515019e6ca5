#include "worker/episode_runner.h"

namespace strider::worker {

EpisodeRunner::EpisodeRunner(const config::EsConfig& config)
    : policy_(config),
      walker_(env::WalkerOptions{.hardcore = config.hardcore,
                                 .max_episode_steps = config.max_episode_steps}) {}

EpisodeOutcome EpisodeRunner::Run(const float* params, const PolicySnapshot& snapshot,
                                  uint64_t env_seed, int step_cap, bool fall_penalty,
                                  common::ObsStats* stats, int stall_steps, double stall_penalty) {
  static_assert(env::kObsSize == common::kPolicyObsSize);
  static_assert(env::kActionSize == common::kPolicyActionSize);
  EpisodeOutcome out;
  const env::Observation first = walker_.Reset(env_seed);
  if (stats != nullptr) stats->Add(first.data());
  common::PolicyAction a = policy_.Reset(params, snapshot.normalizer, first.data());
  bool terminated = false;
  float furthest = walker_.body_states()[0].x;  // the last point the hull advanced from
  int since_advance = 0;
  for (;;) {
    const auto r = walker_.Step(env::Action{a[0], a[1], a[2], a[3]});  // tanh: Step cannot fail
    ++out.steps;
    out.ret += (!fall_penalty && r->reward == -100) ? 0.0 : r->reward;
    terminated = r->terminated;
    if (r->terminated || r->truncated || (step_cap > 0 && out.steps >= step_cap)) break;
    if (stall_steps > 0) {
      const float x = walker_.body_states()[0].x;
      if (x > furthest + kStallMetres) {
        furthest = x;
        since_advance = 0;
      } else if (++since_advance >= stall_steps) {
        out.stalled = true;
        out.ret -= stall_penalty;
        break;
      }
    }
    if (stats != nullptr) stats->Add(r->obs.data());
    a = policy_.Act(r->obs.data());
  }
  out.final_hull_x = walker_.body_states()[0].x;
  out.end = env::EndOf(terminated, walker_.game_over(), out.final_hull_x);
  out.obstacle = env::ObstacleAt(walker_.terrain(), out.final_hull_x);
  return out;
}

}  // namespace strider::worker
