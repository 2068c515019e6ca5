// A checkpoint read as a policy to run: its configuration, parameters and the
// observation normaliser built from its statistics, all validated (the
// parameters must fit the configuration's network). Shared by `evaluate` and
// `render`. An A3C checkpoint gives its noise-free policy: the mean network
// (tanh or softsign output), which is an ES policy network of the same keys.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/normalizer.h"
#include "common/policy_spec.h"
#include "config/es_config.h"
#include "env/terrain.h"
#include "worker/episode_runner.h"

namespace strider::worker {

struct CheckpointPolicy {
  config::EsConfig config;
  std::vector<float> params;
  common::ObsNormalizer normalizer{common::kPolicyObsSize};
  common::ObsStats obs_totals{common::kPolicyObsSize};  // what the normaliser was built from
  uint64_t generation = 0;       // ES: the generation; A3C: the env steps trained
  std::string algorithm = "es";  // "es" or "a3c" (its noise-free mean network)
  bool checksummed = true;       // false: written before checksums, unchecked
};

// `path_or_run_dir`: a checkpoint file, or a run folder (its latest).
StatusOr<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path_or_run_dir);

// Runs episodes 0 .. count-1 on `threads` threads (at least one): each
// thread calls `make_episode` once for a function that holds its own state
// (an environment, a policy runner) and runs one episode by index with it;
// `progress` (may be empty) gets the number done so far, from one thread at
// a time. Whatever the threads, each index runs exactly once.
void ForEachEpisode(size_t count, int threads,
                    const std::function<std::function<void(size_t k)>()>& make_episode,
                    const std::function<void(size_t done)>& progress);

// The true return of one noise-free episode per seed, on `threads` threads
// (returns[k] is seeds[k]'s). `progress` (may be empty) is called with the
// number of episodes done so far, from one thread at a time.
std::vector<double> RunPolicyEpisodes(const CheckpointPolicy& policy,
                                      const std::vector<uint64_t>& seeds, int threads,
                                      const std::function<void(size_t done)>& progress);

// The same with each episode's whole outcome (return, steps, how it ended,
// where the hull stopped), on `terrain` (validated; default the true task).
std::vector<EpisodeOutcome> RunPolicyOutcomes(const CheckpointPolicy& policy,
                                              const std::vector<uint64_t>& seeds, int threads,
                                              const std::function<void(size_t done)>& progress,
                                              const env::TerrainOptions& terrain = {});

}  // namespace strider::worker
