#include "coordinator/run_start.h"

#include <spdlog/spdlog.h>

namespace strider::coordinator {

StatusOr<std::string> ResumePath(const std::string& run_dir, const std::string& prefix,
                                 const std::function<Status(const run::CheckpointBytes&)>& check,
                                 bool fall_back) {
  auto from = run::FindResumePoint(run_dir, prefix, check, fall_back);
  if (!from.ok()) return from.status();
  if (!from->warning.empty()) spdlog::warn("{}", from->warning);
  return from->path;
}

bool CannotStart(const Status& why) {
  spdlog::error("{}", why.message());
  return false;
}

OpenRunOptions OpenRunOptionsOf(const ServerOptions& o, int64_t heartbeat_ms, std::string peers,
                                std::function<bool()> first_checkpoint) {
  return {.bind = {o.bind, o.curve, o.insecure, heartbeat_ms, std::move(peers), o.max_peers,
                   o.relay_bind},
          .run_dir = o.run_dir,
          .quiet = o.quiet,
          .first_checkpoint = o.resume ? std::function<bool()>() : std::move(first_checkpoint),
          .on_listening = o.on_listening,
          .metrics = o.metrics};
}

bool OpenRun(const OpenRunOptions& options, ServerSocket* socket,
             std::optional<RunReporter>* reporter) {
  if (Status s = socket->Bind(options.bind); !s.ok()) {
    spdlog::error("{}", s.message());
    return false;
  }
  if (options.first_checkpoint && !options.first_checkpoint()) return false;
  socket->AttachMetrics(options.metrics.get());
  auto opened = RunReporter::Open(options.run_dir, options.quiet, options.metrics);
  if (!opened.ok()) {
    spdlog::error("tensorboard: {}; check that the run folder is writable and has free space",
                  opened.status().message());
    return false;
  }
  reporter->emplace(std::move(*opened));
  socket->Announce(options.run_dir, options.on_listening);
  return true;
}

}  // namespace strider::coordinator
