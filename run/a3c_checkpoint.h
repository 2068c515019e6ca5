// The A3C run's checkpoint files: checkpoints/latest.pb plus
// checkpoints/steps-NNNNNNNNNN.pb kept alongside, written atomically, read
// back with a size limit and validated. An A3C checkpoint's format_version
// is 101 and an ES checkpoint's 1, so a reader tells them apart from the
// bytes (CheckpointAlgorithm).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
#include "common/normalizer.h"
#include "config/a3c_config.h"
#include "proto/checkpoint.pb.h"
#include "run/run_files.h"

namespace strider::run {

inline constexpr uint32_t kA3cCheckpointFormat = 101;

enum class CheckpointKind { kEs, kA3c };

// Which algorithm's checkpoint `bytes` hold (from the format version alone;
// full validation is the matching Parse*'s job).
StatusOr<CheckpointKind> CheckpointAlgorithm(std::string_view bytes, const std::string& name);

// An A3C checkpoint, parsed and checked for consistency: a valid config,
// parameters of the config's network size, finite values, a normaliser of 24
// dimensions, an optimizer state of the parameters' size.
struct A3cCheckpointData {
  wire::A3cCheckpoint message;
  config::A3cConfig config;
  common::ObsStats obs_totals{24};
};
StatusOr<A3cCheckpointData> ParseA3cCheckpoint(std::string_view bytes, const std::string& name);
StatusOr<A3cCheckpointData> LoadA3cCheckpoint(const std::string& path_or_run_dir);

// An A3C checkpoint's noise-free policy: its mean network (an MLP, or the
// LSTM cell and its head, the convolutions, the mixture) is the ES policy
// network of config::PolicyConfigOf(config) whose parameters are the first
// policy_params() of the checkpoint's.
std::vector<float> A3cPolicyParams(const A3cCheckpointData& ckpt);

// A checkpoint to warm-start an ES run from: an ES checkpoint as it is, or
// an A3C checkpoint's noise-free policy and observation statistics as an ES
// checkpoint of generation 0 (its config PolicyConfigOf the A3C one's; no
// optimizer state, which a warm start does not take). *checksummed (if
// given) says whether the file had a checksum.
StatusOr<wire::EsCheckpoint> LoadWarmStartCheckpoint(const std::string& path_or_run_dir,
                                                     bool* checksummed = nullptr);

// checkpoints/latest.pb and checkpoints/steps-<env steps>.pb of `run_dir`.
Status SaveA3cCheckpoint(const std::string& run_dir, const wire::A3cCheckpoint& ckpt);

// Drops the metrics rows past `env_steps` (on resume, so that redone progress
// is not listed twice). Rewrites run_dir/metrics.jsonl atomically
// (FilterMetrics): keeps rows without env steps, drops torn lines.
Status TruncateA3cMetrics(const std::string& run_dir, uint64_t env_steps);

}  // namespace strider::run
