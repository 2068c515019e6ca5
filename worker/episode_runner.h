// Runs walker episodes with a trained policy (MLP or LSTM, common/policy_runner.h:
// raw observation -> input transform (the normaliser, or clip_scale) -> history
// stack -> network -> action). One runner per thread: it owns its environment
// and its policy runner.
#pragma once

#include <cstdint>
#include <vector>

#include "common/normalizer.h"
#include "common/policy_runner.h"
#include "common/policy_spec.h"
#include "config/es_config.h"
#include "env/course.h"
#include "env/walker.h"

namespace strider::worker {

// What every episode of one generation is evaluated with.
struct PolicySnapshot {
  uint64_t generation = 0;
  std::vector<float> params;
  common::ObsNormalizer normalizer{common::kPolicyObsSize};  // published mean and std
  int episode_step_cap = 0;                                  // 0 = no cap beyond the time limit
};

// How far past its furthest point the hull must get to count as advancing.
inline constexpr float kStallMetres = 1.0f;

struct EpisodeOutcome {
  double ret = 0;  // true return, or shaped (no fall penalty) if asked for
  int steps = 0;
  env::EpisodeEnd end =
      env::EpisodeEnd::kTimedOut;  // a step cap's or stall's cut counts as timed out
  bool stalled = false;            // ended by stall_steps
  float final_hull_x = 0;          // after the last step (m)
  env::CourseFeature obstacle = env::CourseFeature::kGrass;  // at the hull after the last step
};

class EpisodeRunner {
 public:
  explicit EpisodeRunner(const config::EsConfig& config);

  int num_params() const { return policy_.num_params(); }
  // The terrain of the episodes from the next Run on (validated; the default
  // is the reference's).
  void set_terrain(const env::TerrainOptions& terrain) { walker_.set_terrain_options(terrain); }

  // One episode of `params` (num_params() floats) on environment `env_seed`.
  // `step_cap` > 0 cuts it after that many steps. `fall_penalty` false counts
  // the -100 of a fall as 0. `stall_steps` > 0 ends it once the hull has gone
  // that many steps without getting kStallMetres past its furthest point
  // (EsConfig::stall_steps), less `stall_penalty` from its return. Raw
  // observations go into `stats` if non-null.
  EpisodeOutcome Run(const float* params, const PolicySnapshot& snapshot, uint64_t env_seed,
                     int step_cap, bool fall_penalty, common::ObsStats* stats, int stall_steps = 0,
                     double stall_penalty = 0);

 private:
  common::PolicyRunner policy_;
  env::BipedalWalker walker_;
};

}  // namespace strider::worker
