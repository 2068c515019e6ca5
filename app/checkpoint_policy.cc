#include "app/checkpoint_policy.h"

#include "common/mlp.h"
#include "coordinator/run_files.h"
#include "proto/convert.h"

namespace strider::app {

StatusOr<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path) {
  auto ckpt = coordinator::LoadCheckpoint(path);
  if (!ckpt.ok()) return ckpt.status();
  auto config = proto::FromWire(ckpt->config());
  if (!config.ok()) return Status::Error("checkpoint " + path + ": " + config.status().message());
  auto stats = proto::FromWire(ckpt->obs_totals(), common::kPolicyObsSize);
  if (!stats.ok()) return Status::Error("checkpoint " + path + ": " + stats.status().message());
  CheckpointPolicy p;
  p.config = *config;
  p.params.assign(ckpt->params().begin(), ckpt->params().end());
  p.normalizer.Update(*stats);
  p.generation = ckpt->generation();
  const int want = common::Mlp(common::PolicyShape(p.config)).num_params();
  if (static_cast<int>(p.params.size()) != want) {
    return Status::Error("checkpoint " + path + " holds " + std::to_string(p.params.size()) +
                         " parameters, its configuration's network has " + std::to_string(want));
  }
  return p;
}

}  // namespace strider::app
