// Reads an A3C run configuration from a TOML file (flat keys named like the
// fields of config::A3cConfig), validated; unknown keys are errors.
#pragma once

#include <string>
#include <string_view>

#include "base/status.h"
#include "config/a3c_config.h"
#include "run/toml_keys.h"

namespace strider::run {

// Applies the keys of `path` on top of `base`.
StatusOr<config::A3cConfig> LoadA3cConfigFile(const std::string& path, config::A3cConfig base);
// The same on a file's text; `name` labels the errors.
StatusOr<config::A3cConfig> ParseA3cConfig(std::string_view text, const std::string& name,
                                           config::A3cConfig base);

// The setter of each key, built once from config::A3cSettings(): what the
// file reader and the flags (app/setting_flags.h) apply.
const toml_keys::Keys<config::A3cConfig>& A3cConfigKeys();

// The TOML text of a config (what `strider train --algo a3c` saves as
// RUN_DIR/config.toml); ParseA3cConfig reads it back to the same config.
std::string A3cConfigToToml(const config::A3cConfig& c);

}  // namespace strider::run
