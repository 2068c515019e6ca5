// Where a --resume continues from, for the ES and A3C run records
// (es_run_record.h, a3c_run_record.h): the checkpoint chosen in the run
// folder (the newest good one, with fall_back), then loaded. The rest of a
// run's start is the peer-serving loop's (peer_server.h).
#pragma once

#include <functional>
#include <string>

#include "base/status.h"
#include "run/run_files.h"

namespace strider::coordinator {

// The path of the checkpoint a --resume continues from (run::FindResumePoint
// with `prefix` and `check`); the fall-back warning, if any, is logged.
StatusOr<std::string> ResumePath(const std::string& run_dir, const std::string& prefix,
                                 const std::function<Status(const run::CheckpointBytes&)>& check,
                                 bool fall_back);

// The checkpoint a --resume continues from: ResumePath with `parse`
// (run::ParseCheckpoint, run::ParseA3cCheckpoint) checking each candidate,
// then `load` reading the one chosen, whose path is put in `*path`. The error
// starts "cannot resume: ".
template <typename Parse, typename Load>
auto LoadResumePoint(const std::string& run_dir, const std::string& prefix, bool fall_back,
                     Parse parse, Load load, std::string* path) -> decltype(load(*path)) {
  auto from = ResumePath(
      run_dir, prefix,
      [&](const run::CheckpointBytes& f) { return parse(f.bytes, f.path).status(); }, fall_back);
  if (!from.ok()) return from.status().Context("cannot resume");
  *path = *from;
  auto loaded = load(*path);
  if (!loaded.ok()) return loaded.status().Context("cannot resume");
  return loaded;
}

}  // namespace strider::coordinator
