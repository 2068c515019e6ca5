#include "app/a3c_evaluator.h"

#include "common/es_seeds.h"
#include "common/return_stats.h"
#include "config/a3c_shape.h"
#include "worker/episode_runner.h"

namespace strider::app {

coordinator::A3cEvaluator MakeA3cEvaluator() {
  return [](const config::A3cConfig& config, const std::vector<float>& policy,
            const std::vector<float>& obs_mean, const std::vector<float>& obs_std) {
    worker::EpisodeRunner runner(config::PolicyConfigOf(config));
    worker::PolicySnapshot snap;
    snap.params = policy;
    snap.normalizer.Set(obs_mean, obs_std);
    common::ReturnStats stats;
    coordinator::A3cEvalResult r;
    for (int j = 0; j < config.eval_episodes; ++j) {
      const worker::EpisodeOutcome e = runner.Run(
          snap.params.data(), snap, common::ValidationEnvSeed(static_cast<uint64_t>(j)), 0,
          /*fall_penalty=*/true, nullptr);
      stats.Add(e.ret);
      r.steps += static_cast<uint64_t>(e.steps);
    }
    r.mean = stats.mean();
    r.std = stats.std();
    return r;
  };
}

}  // namespace strider::app
