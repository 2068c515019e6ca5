// The A3C side of `strider train --algo a3c` and `strider coordinator --algo
// a3c`: flags of A3C's own, plus the ones shared with ES (--config, --seed,
// --hardcore, --eval-episodes, --out, --resume, and the policy's --history,
// --policy, --lstm-size), resolved once into the parameter server's options. ES-only flags given
// with --algo a3c are errors, never silently ignored.
#pragma once

#include <CLI/CLI.hpp>

#include "app/es_flags.h"
#include "base/status.h"
#include "config/a3c_config.h"
#include "coordinator/a3c_server.h"

namespace strider::app {

// Adds the A3C table's flags that `cmd` does not have from AddEsFlags (its
// own: --total-steps, --n-steps ...), into `flags`' settings.
void AddA3cFlags(CLI::App* cmd, EsFlags* flags);

// The server's options: `server` (the command's bind, CURVE, /metrics...)
// with the run folder, --resume and --init-from of the flags; on a new run
// the resolved config, also saved as OUT/config.toml; on --resume the
// checkpoint's, with what the flags ask of it (app/run_config.h). `cmd` tells whether --out was
// given (it defaults to runs/a3c); ES-only flags are refused.
StatusOr<coordinator::A3cServerOptions> A3cServerOptionsFromFlags(
    const CLI::App& cmd, const EsFlags& flags, coordinator::ServerOptions server = {});

}  // namespace strider::app
