// SIGINT and SIGTERM in the `strider` program: they set one process-wide
// stop flag, which the run functions of coordinator/ and worker/ watch (the
// libraries install no handlers): a server checkpoints and stops, a worker
// says BYE and exits. Only app/ installs them.
#pragma once

#include <atomic>

namespace strider::app {

// Clears the flag and installs the handlers (again): call it before the run
// announces its endpoint, so a signal from then on stops the run instead of
// killing the process. Returns the flag to hand to the run function.
const std::atomic<bool>& WatchStopSignals();

// Sets the flag, as a signal would (`strider compare` ends a run at its budget).
void RequestStop();

}  // namespace strider::app
