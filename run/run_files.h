// The run folder: config, checkpoints/, metrics.jsonl. Every file is written
// atomically (temporary file, fsync, rename), and every file read back is
// decoded with a size limit and validated.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "base/status.h"
#include "config/size_limits.h"
#include "proto/checkpoint.pb.h"
#include "run/atomic_file.h"

namespace strider::run {

inline constexpr uint32_t kCheckpointFormat = 1;

inline constexpr size_t kMaxCheckpointBytes = config::kMaxCheckpointBytes;

// A new run's id: 16 random hex digits. Workers send it with every message,
// so that messages of another run (or an earlier one) are told apart.
std::string NewRunId();

// A checkpoint message of either algorithm, sealed with its checksum
// (checkpoint_file.h), written atomically to `path`.
Status WriteCheckpointFile(const std::string& path, const google::protobuf::MessageLite& ckpt);
// checkpoints/latest.pb, plus checkpoints/gen-NNNNNN.pb kept alongside.
Status SaveCheckpoint(const std::string& run_dir, const wire::EsCheckpoint& ckpt);
// Writes `ckpt`, sealed (checkpoint_file.h), as checkpoints/`name` and as
// checkpoints/latest.pb of `run_dir`, each atomically; the ES and A3C savers
// differ only in the name.
Status SaveNumberedCheckpoint(const std::string& run_dir, const std::string& name,
                              const google::protobuf::MessageLite& ckpt);
// Reads a checkpoint file, or a run folder's checkpoints/latest.pb, with the
// size limit, and checks its checksum: its path and message bytes (of either
// algorithm). A damaged file is an error naming the file and what to do.
struct CheckpointBytes {
  std::string path;
  std::string bytes;        // the message, without the file's header
  bool checksummed = true;  // false: written before checksums, unchecked
};
StatusOr<CheckpointBytes> ReadCheckpointBytes(const std::string& path_or_run_dir);

// The newest of run_dir/checkpoints/<prefix>*.pb (by name, which sorts by
// generation or env steps) that reads and passes `check`; an error if none
// does. What --resume falls back to when latest.pb is damaged.
StatusOr<std::string> NewestGoodCheckpoint(
    const std::string& run_dir, const std::string& prefix,
    const std::function<Status(const CheckpointBytes&)>& check);

// Where --resume starts: run_dir's checkpoints/latest.pb if it reads and
// passes `check`. If it does not, an error that names the newest good
// checkpoint and the flag to resume from it (--fall-back); with `fall_back`,
// that checkpoint, and a warning saying so. `prefix` is its files' (gen-,
// steps-).
struct ResumePoint {
  std::string path;
  std::string warning;  // empty when latest.pb is used and has its checksum
};
StatusOr<ResumePoint> FindResumePoint(const std::string& run_dir, const std::string& prefix,
                                      const std::function<Status(const CheckpointBytes&)>& check,
                                      bool fall_back);

// Reads an ES checkpoint file (or a run folder's latest) with limits and
// checks; *checksummed (if given) says whether it had a checksum.
StatusOr<wire::EsCheckpoint> LoadCheckpoint(const std::string& path_or_run_dir,
                                            bool* checksummed = nullptr);
// The same checks on a checkpoint's bytes; `name` labels the errors.
StatusOr<wire::EsCheckpoint> ParseCheckpoint(std::string_view bytes, const std::string& name);

// Appends one JSON line to run_dir/metrics.jsonl with a single write().
Status AppendMetricsLine(const std::string& run_dir, const std::string& json_line);
// Drops metrics lines of generations >= `generation`, and rows without one
// (on resume, so that a redone generation is not listed twice): FilterMetrics.
Status TruncateMetrics(const std::string& run_dir, uint64_t generation);
// Rewrites run_dir/metrics.jsonl (atomically) with the rows `keep` accepts; a
// line that is not a JSON object (torn by a crash) is dropped. No file: OK.
Status FilterMetrics(const std::string& run_dir,
                     const std::function<bool(const nlohmann::json&)>& keep);

}  // namespace strider::run
