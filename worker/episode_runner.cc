#include "worker/episode_runner.h"

namespace strider::worker {

EpisodeRunner::EpisodeRunner(const common::EsConfig& config)
    : mlp_(common::PolicyShape(config)),
      walker_(env::WalkerOptions{.hardcore = config.hardcore,
                                 .max_episode_steps = config.max_episode_steps}),
      history_(config.history),
      normalized_(env::kObsSize),
      action_(env::kActionSize) {}

EpisodeOutcome EpisodeRunner::Run(const float* params, const PolicySnapshot& snapshot,
                                  uint64_t env_seed, int step_cap, bool fall_penalty,
                                  common::ObsStats* stats) {
  auto observe = [&](const env::Observation& obs, bool reset) {
    if (stats != nullptr) stats->Add(obs.data());
    env::Observation n{};
    snapshot.normalizer.Apply(obs.data(), n.data());
    if (reset) {
      history_.Reset(n);
    } else {
      history_.Push(n);
    }
  };
  EpisodeOutcome out;
  observe(walker_.Reset(env_seed), true);
  bool terminated = false;
  for (;;) {
    mlp_.Forward(params, history_.stacked().data(), action_.data());
    const env::Action a{action_[0], action_[1], action_[2], action_[3]};
    const auto r = walker_.Step(a);  // tanh outputs are finite: Step cannot fail
    ++out.steps;
    out.ret += (!fall_penalty && r->reward == -100) ? 0.0 : r->reward;
    terminated = r->terminated;
    if (r->terminated || r->truncated || (step_cap > 0 && out.steps >= step_cap)) break;
    observe(r->obs, false);
  }
  out.final_hull_x = walker_.body_states()[0].x;
  out.end = env::EndOf(terminated, walker_.game_over(), out.final_hull_x);
  out.obstacle = env::ObstacleAt(walker_.terrain(), out.final_hull_x);
  return out;
}

}  // namespace strider::worker
