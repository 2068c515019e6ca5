// How a server's run ended: what RunEsCoordinator and RunA3cServer return.
// The caller (app/) owns the stop flag they watch and the process exit code,
// which it makes of `status` (app/exit_codes.h: ExitCodeOf).
#pragma once

#include "base/status.h"

namespace strider::coordinator {

struct RunOutcome {
  // Ok when done or stopped cleanly; else why it could not start (a bad
  // resume, a port in use, an unwritable run folder), or the write that
  // failed and stopped it, each with its kind.
  Status status = Status::Ok();
  // It ran to the end (all generations, all env steps); false: it was
  // stopped (resumable from its checkpoint), or it failed.
  bool finished = false;
};

}  // namespace strider::coordinator
