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

}  // namespace strider::coordinator
