// A run's configuration as `strider train` and `strider coordinator` resolve
// it, for ES (config::EsConfig) and A3C (config::A3cConfig) alike: the
// defaults, then the --config file's keys, then the flags, validated; on a new
// run also saved as RUN_DIR/config.toml.
#pragma once

#include <string>

#include "app/es_flags.h"
#include "app/setting_flags.h"
#include "base/status.h"
#include "config/settings.h"
#include "run/run_files.h"

namespace strider::app {

// Defaults <- `load(shared.config_file, defaults)` <- the flags of `table`
// through `setters` (app/setting_flags.h: `run`, `other` and `keys_file` name the run's kind,
// the other one and its keys' documentation for the errors), then `validate`.
template <typename Config, typename LoadFn>
StatusOr<Config> ResolveRunConfig(const EsFlags& shared, LoadFn load,
                                  Status (*validate)(const Config&),
                                  const config::Settings<Config>& table,
                                  const run::toml_keys::Keys<Config>& setters, const char* run,
                                  const char* other, const char* keys_file) {
  Config c;
  if (!shared.config_file.empty()) {
    auto loaded = load(shared.config_file, c);
    if (!loaded.ok()) return loaded.status();
    c = *loaded;
  }
  if (Status s = ApplySettingFlags(shared.settings, table, setters, run, other, keys_file, &c);
      !s.ok())
    return s;
  if (Status s = validate(c); !s.ok()) return s;
  return c;
}

// A new run's resolved `config`, saved as RUN_DIR/config.toml; or its error.
template <typename Config>
StatusOr<Config> SaveNewRunConfig(StatusOr<Config> config, const std::string& run_dir,
                                  std::string (*to_toml)(const Config&)) {
  if (!config.ok()) return config;
  if (Status s = run::WriteFileAtomically(run_dir + "/config.toml", to_toml(*config)); !s.ok()) {
    return s;
  }
  return config;
}

}  // namespace strider::app
