// A checkpoint read as a policy to run: its configuration, parameters and the
// observation normaliser built from its statistics, all validated (the
// parameters must fit the configuration's network). Shared by `evaluate` and
// `render`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/es_config.h"
#include "common/normalizer.h"
#include "common/policy_shape.h"
#include "common/status.h"

namespace strider::app {

struct CheckpointPolicy {
  common::EsConfig config;
  std::vector<float> params;
  common::ObsNormalizer normalizer{common::kPolicyObsSize};
  uint64_t generation = 0;
};

// `path_or_run_dir`: a checkpoint file, or a run folder (its latest).
StatusOr<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path_or_run_dir);

}  // namespace strider::app
