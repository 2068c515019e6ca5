// Reads an ES run configuration from a TOML file (flat keys named like the
// fields of config::EsConfig), validated; unknown keys are errors, so that a
// typo never silently trains with a default.
#pragma once

#include <string>
#include <string_view>

#include "base/status.h"
#include "config/es_config.h"
#include "config/size_limits.h"
#include "run/toml_keys.h"

namespace strider::run {

inline constexpr size_t kMaxConfigBytes = config::kMaxConfigBytes;  // config/size_limits.h

// Applies the keys of `path` on top of `base`.
StatusOr<config::EsConfig> LoadEsConfigFile(const std::string& path, config::EsConfig base);
// The same on a file's text; `name` labels the errors.
StatusOr<config::EsConfig> ParseEsConfig(std::string_view text, const std::string& name,
                                         config::EsConfig base);

// The setter of each key, built once from config::EsSettings(): what the
// file reader and the flags (app/setting_flags.h) apply.
const toml_keys::Keys<config::EsConfig>& EsConfigKeys();

// The TOML text of a config (what `strider train` saves as RUN_DIR/config.toml).
std::string EsConfigToToml(const config::EsConfig& c);

}  // namespace strider::run
