// TensorBoard event files of a run: RUN_DIR/events.out.tfevents.<unix
// seconds>.<hostname>, TFRecord-framed (run/tfrecord.h) Event
// messages (proto/tensorboard.proto), readable by `tensorboard --logdir`.
//
// Contract: Open creates a new file whose first record is an Event with
// file_version "brain.Event:2"; each AddScalars appends one Event holding one
// simple_value per tag; Flush hands the buffered records to the kernel (no
// fsync). Records are only appended, never rewritten: a crash can leave a torn
// final record, which TensorBoard tolerates (it stops reading that file at
// the tear) and which ReadEventFile reports as an error naming the record. A
// resumed run opens a new file beside the old ones; TensorBoard merges all the
// event files of a folder. Errors are Statuses; nothing throws.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/status.h"

namespace strider::run {

inline constexpr char kEventFileVersion[] = "brain.Event:2";

class TensorBoardWriter {
 public:
  // Creates RUN_DIR (if needed) and a new event file in it, and writes the
  // file_version record. If a file of that name exists (two opens in the same
  // second), a numeric suffix keeps the new one apart.
  static StatusOr<TensorBoardWriter> Open(const std::string& run_dir);

  // Appends one Event at `step` with `wall_time` (seconds since the epoch).
  Status AddScalars(int64_t step, double wall_time,
                    const std::vector<std::pair<std::string, float>>& scalars);
  // Writes out what is buffered.
  Status Flush();

  const std::string& path() const { return path_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  TensorBoardWriter(std::string path, std::FILE* f) : path_(std::move(path)), file_(f) {}
  Status Append(const std::string& event_bytes);

  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace strider::run
