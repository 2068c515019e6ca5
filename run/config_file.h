// A run's configuration file, for ES (config::EsConfig) and A3C
// (config::A3cConfig) alike: flat TOML keys named like the config's fields,
// read on top of a base and validated; unknown keys are errors, so that a typo
// never silently trains with a default. The writer's text reads back to the
// same config. Written once over config::kKind<C>, instantiated for both.
#pragma once

#include <set>
#include <string>
#include <string_view>

#include "base/status.h"
#include "config/a3c_config.h"
#include "config/es_config.h"
#include "run/toml_keys.h"

namespace strider::run {

// Applies the keys of `path` on top of `base`; `keys`, if given, receives the
// keys the file sets.
template <typename C>
StatusOr<C> LoadConfigFile(const std::string& path, C base = C{},
                           std::set<std::string>* keys = nullptr);
// The same on a file's text; `name` labels the errors.
template <typename C>
StatusOr<C> ParseConfig(std::string_view text, const std::string& name, C base = C{},
                        std::set<std::string>* keys = nullptr);

// The setter of each key, built once from the kind's settings table: what the
// file reader and the flags (app/setting_flags.h) apply.
template <typename C>
const toml_keys::Keys<C>& ConfigKeys();

// The TOML text of a config (what `strider train` saves as RUN_DIR/config.toml).
template <typename C>
std::string ConfigToToml(const C& c);

}  // namespace strider::run
