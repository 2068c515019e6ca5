// How a server's run ended: what RunEsCoordinator and RunA3cServer return.
// The caller (app/) owns the stop flag they watch and the process exit code.
#pragma once

namespace strider::coordinator {

struct RunOutcome {
  // 0 when done or stopped cleanly, 1 when it could not start,
  // run::kExitWriteFailed (run/run_files.h) when a write failed.
  int exit_code = 0;
  // It ran to the end (all generations, all env steps); false: it was
  // stopped (resumable from its checkpoint), or it failed.
  bool finished = false;
};

}  // namespace strider::coordinator
