// The run folder: config, checkpoints/, metrics.jsonl. Every file is written
// atomically (temporary file, fsync, rename), and every file read back is
// decoded with a size limit and validated.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"
#include "proto/checkpoint.pb.h"

namespace strider::coordinator {

inline constexpr uint32_t kCheckpointFormat = 1;
inline constexpr size_t kMaxCheckpointBytes = 256u << 20;

// A new run's id: 16 random hex digits. Workers send it with every message,
// so that messages of another run (or an earlier one) are told apart.
std::string NewRunId();

// Writes `contents` to `path` atomically; creates the parent folder.
Status WriteFileAtomically(const std::string& path, const std::string& contents);

// checkpoints/latest.pb, plus checkpoints/gen-NNNNNN.pb kept alongside.
Status SaveCheckpoint(const std::string& run_dir, const wire::EsCheckpoint& ckpt);
// Reads a checkpoint file, or a run folder's checkpoints/latest.pb, with the
// size limit: its path and bytes (of either algorithm).
struct CheckpointBytes {
  std::string path;
  std::string bytes;
};
StatusOr<CheckpointBytes> ReadCheckpointBytes(const std::string& path_or_run_dir);

// Reads an ES checkpoint file (or a run folder's latest) with limits and checks.
StatusOr<wire::EsCheckpoint> LoadCheckpoint(const std::string& path_or_run_dir);
// The same checks on a checkpoint's bytes; `name` labels the errors.
StatusOr<wire::EsCheckpoint> ParseCheckpoint(std::string_view bytes, const std::string& name);

// Appends one JSON line to run_dir/metrics.jsonl with a single write().
Status AppendMetricsLine(const std::string& run_dir, const std::string& json_line);
// Drops metrics lines of generations >= `generation` (on resume, so that a
// redone generation is not listed twice). Rewrites the file atomically.
Status TruncateMetrics(const std::string& run_dir, uint64_t generation);

}  // namespace strider::coordinator
