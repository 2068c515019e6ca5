// Command-line flags shared by `strider train` and `strider coordinator`: a
// config file plus overrides of its most used keys (the ones the settings
// tables mark as flags: app/setting_flags.h), resolved once into an EsConfig.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/setting_flags.h"
#include "base/status.h"
#include "config/es_config.h"
#include "coordinator/es_coordinator.h"

namespace strider::app {

struct EsFlags {
  std::string config_file;  // TOML; empty = built-in defaults
  SettingFlags settings;    // the tables' flags given (--seed, --sigma, --n-steps ...)
  std::string out = "runs/es";
  bool resume = false;
  bool fall_back = false;  // --resume from the newest good checkpoint if latest.pb is damaged
  std::string init_from;   // warm start from another run's checkpoint
};

void AddEsFlags(CLI::App* cmd, EsFlags* flags);
// The coordinator's options the flags describe: `server` (the command's
// bind, CURVE, /metrics...) with the run folder, --resume and --init-from of
// the flags; on a new run the resolved config, also saved as
// OUT/config.toml; on --resume the checkpoint's, with what the flags ask of
// it (app/run_config.h).
StatusOr<coordinator::CoordinatorOptions> CoordinatorOptionsFromFlags(
    const EsFlags& flags, coordinator::ServerOptions server = {});

}  // namespace strider::app
