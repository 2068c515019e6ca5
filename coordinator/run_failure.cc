#include "coordinator/run_failure.h"

#include <spdlog/spdlog.h>

namespace strider::coordinator {

void RunFailure::Fail(const Status& s) {
  if (failed()) return;
  // A failure is never Ok, whatever the caller passed.
  failure_ = s.ok() ? Status::Error(StatusCode::kIoError, "write (no reason given)") : s;
  spdlog::error("writing the {} failed; the run stops", failure_.message());
}

std::string RunFailure::LastWords(const std::string& run, const std::string& position,
                                  const std::string& run_dir) const {
  // What was saved before stays: the files are written atomically.
  return run + " stopped at " + position + ": writing the " + failure_.message() +
         ". Its last good checkpoint, " + run_dir + "/checkpoints/latest.pb" +
         (last_saved_ ? " (" + *last_saved_ + ")" : "") +
         ", is unchanged: free space on the disk or make the run folder writable, then "
         "continue with --resume";
}

}  // namespace strider::coordinator
