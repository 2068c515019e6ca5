// A run's failed write and its last checkpoint, for the ES coordinator and the
// A3C parameter server alike. A write that fails (a checkpoint, a metrics row,
// a TensorBoard event, best.pb) stops the run: the first one is kept and named
// in the run's last words, with the last checkpoint written before it, which
// the atomic writes (run/atomic_file.h) leave as it was. Not thread-safe.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "base/status.h"

namespace strider::coordinator {

class RunFailure {
 public:
  // A write failed (`s` names it, and its kind: kIoError, or kNotFound for
  // a folder that went away): logged; the run stops. Only the first is kept.
  void Fail(const Status& s);
  // The same, with `what` (the write) in front of `s`.
  void Fail(const std::string& what, const Status& s) { Fail(s.Context(what)); }
  bool failed() const { return !failure_.ok(); }
  // The first failed write, with its kind (what the run's exit code is made
  // of: app/exit_codes.h); Ok while none has failed.
  const Status& failure() const { return failure_; }

  // A checkpoint was written at `position` ("generation 5", "1000 env steps").
  void Saved(std::string position) { last_saved_ = std::move(position); }
  // The outcome of writing the checkpoint at `position`: Saved, or Fail
  // ("checkpoint at <position>: ..."). True if it was written.
  bool Checkpointed(const std::string& position, const Status& s) {
    if (!s.ok()) {
      Fail("checkpoint at " + position, s);
      return false;
    }
    Saved(position);
    return true;
  }

  // The run's last words after a failure: "<run> stopped at <position>:
  // writing the <failure>. Its last good checkpoint, <run_dir>/checkpoints/
  // latest.pb (<last saved position>), is unchanged: ..." and what to do.
  std::string LastWords(const std::string& run, const std::string& position,
                        const std::string& run_dir) const;

 private:
  Status failure_ = Status::Ok();          // the write that failed; Ok: none
  std::optional<std::string> last_saved_;  // where the last checkpoint was written
};

}  // namespace strider::coordinator
