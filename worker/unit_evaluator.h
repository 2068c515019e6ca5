// Evaluates one work unit: for a TRAIN unit, each episode pair's two
// episodes (theta + sigma*eps, theta - sigma*eps) on its environment seed
// (episode pair q: antithetic pair q / k on terrain q % k, k =
// episodes_per_candidate), on the generation's curriculum terrain (config/curriculum.h); for an
// EVAL unit, the noise-free policy on validation seeds with the true reward,
// no episode cap and the unmodified terrain. Owned by one thread.
#pragma once

#include <vector>

#include "common/noise.h"
#include "config/es_config.h"
#include "proto/wire.pb.h"
#include "worker/episode_runner.h"

namespace strider::worker {

class UnitEvaluator {
 public:
  explicit UnitEvaluator(const config::EsConfig& config);
  // `snapshot` must match unit.generation().
  wire::UnitResult Evaluate(const wire::WorkUnit& unit, const PolicySnapshot& snapshot);

 private:
  config::EsConfig config_;
  common::NoiseSource noise_;
  EpisodeRunner runner_;
  std::vector<float> eps_;
  std::vector<float> perturbed_;
};

// The snapshot a (validated) generation's data describes.
PolicySnapshot SnapshotFromWire(const wire::GenerationData& data);

// Checks a generation's data against the config: sizes, finite values,
// positive standard deviations. The error names what was wrong.
Status ValidateGenerationData(const wire::GenerationData& data, const config::EsConfig& config);

}  // namespace strider::worker
