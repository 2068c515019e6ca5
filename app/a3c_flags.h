// The A3C side of `strider train --algo a3c` and `strider coordinator --algo
// a3c`: flags of A3C's own, plus the ones shared with ES (--config, --seed,
// --hardcore, --eval-episodes, --out, --resume, and the policy's --history,
// --policy, --lstm-size), resolved once into the parameter server's options. ES-only flags given
// with --algo a3c are errors, never silently ignored.
#pragma once

#include <optional>

#include <CLI/CLI.hpp>

#include "app/es_flags.h"
#include "base/status.h"
#include "config/a3c_config.h"
#include "coordinator/a3c_server.h"

namespace strider::app {

struct A3cFlags {
  std::optional<uint64_t> total_steps, eval_every_steps;
  std::optional<int> envs_per_learner, n_steps, max_staleness;
  std::optional<double> learning_rate;
};

void AddA3cFlags(CLI::App* cmd, A3cFlags* flags);

// Defaults <- config file <- flags, validated.
StatusOr<config::A3cConfig> ResolveA3cConfig(const EsFlags& shared, const A3cFlags& flags);

// The server's options: `server` (the command's bind, CURVE, /metrics...)
// with the run folder, --resume and --init-from of the flags; on a new run
// the resolved config, also saved as OUT/config.toml; on --resume the
// checkpoint's. `cmd` tells which flags were given (ES-only ones are
// refused; --out defaults to runs/a3c).
StatusOr<coordinator::A3cServerOptions> A3cServerOptionsFromFlags(
    const CLI::App& cmd, const EsFlags& shared, const A3cFlags& flags,
    coordinator::ServerOptions server = {});

}  // namespace strider::app
