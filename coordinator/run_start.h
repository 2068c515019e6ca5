// What the ES coordinator and the A3C parameter server both do to start a
// run: find the checkpoint a --resume continues from, and, once the run's
// state is set, open it (bind, first checkpoint, reporter, announcement).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "common/status.h"
#include "coordinator/run_reporter.h"
#include "coordinator/server_options.h"
#include "coordinator/server_socket.h"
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

// Logs why a run cannot start; false (what Start returns then).
bool CannotStart(const Status& why);

struct OpenRunOptions {
  ServerSocketOptions bind;  // the socket's endpoint, CURVE and heartbeat
  std::string run_dir;       // where the reporter writes
  bool quiet = false;        // no console lines
  // A new run's first checkpoint (so a run can always resume), false if it
  // failed (it logs why); none for a resumed run.
  std::function<bool()> first_checkpoint;
  // Called with the actual endpoint once bound (ServerOptions::on_listening).
  std::function<void(const std::string& endpoint)> on_listening;
  // The /metrics endpoint the socket's counters and the reporter's rows go
  // to (ServerOptions::metrics); none: off.
  std::shared_ptr<metrics::Exporter> metrics;
};

// The OpenRunOptions of a server's options `o`: its bind and CURVE with
// `heartbeat_ms` for peers called `peers`, its run folder, `first_checkpoint`
// unless it resumes, and its /metrics endpoint.
OpenRunOptions OpenRunOptionsOf(const ServerOptions& o, int64_t heartbeat_ms, std::string peers,
                                std::function<bool()> first_checkpoint);

// Binds `socket`, writes the first checkpoint, opens `*reporter` (a new
// TensorBoard event file per session), attaches both to the /metrics
// endpoint if any, and announces the endpoint. False,
// with the reason logged, if any step failed.
bool OpenRun(const OpenRunOptions& options, ServerSocket* socket,
             std::optional<RunReporter>* reporter);

}  // namespace strider::coordinator
