// A run's configuration as `strider train` and `strider coordinator` resolve
// it, for ES (config::EsConfig) and A3C (config::A3cConfig) alike: the
// defaults, then the --config file's keys, then the flags, validated; on a new
// run also saved as RUN_DIR/config.toml; on --resume what the command asks
// of the saved one.
#pragma once

#include <optional>
#include <set>
#include <string>

#include "app/es_flags.h"
#include "app/setting_flags.h"
#include "base/status.h"
#include "config/settings.h"
#include "coordinator/run_start.h"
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

// The keys a --config file sets (the file parses: ResolveRunConfig read it).
std::set<std::string> ConfigFileKeys(const std::string& path);

// What a --resume command asks of the run's configuration (none if it gives
// no --config and no setting flag): the config they give, resolved as a new
// run's would be, and the keys they name. The server holds it against the
// checkpoint's (coordinator::ApplyResumeRequest). `resolve`: ResolveEsConfig,
// ResolveA3cConfig.
template <typename Config>
StatusOr<std::optional<coordinator::ResumeRequest<Config>>> ResumeRequestOf(
    const EsFlags& shared, StatusOr<Config> (*resolve)(const EsFlags&)) {
  if (shared.config_file.empty() && shared.settings.given.empty()) {
    return std::optional<coordinator::ResumeRequest<Config>>();
  }
  auto config = resolve(shared);
  if (!config.ok()) return config.status();
  coordinator::ResumeRequest<Config> asked{.config = *config, .keys = {}};
  if (!shared.config_file.empty()) asked.keys = ConfigFileKeys(shared.config_file);
  for (const auto& given : shared.settings.given) asked.keys.insert(given.first);
  return std::optional(std::move(asked));
}

// The run's configuration as the flags give it: on a new run the resolved
// one (`resolve`: ResolveEsConfig, ResolveA3cConfig), saved as
// RUN_DIR/config.toml (`to_toml`), into `*config`; on --resume what the
// command asks of the saved one (ResumeRequestOf) into `*asked`.
template <typename Config>
Status RunConfigFromFlags(const EsFlags& flags, const std::string& run_dir,
                          StatusOr<Config> (*resolve)(const EsFlags&),
                          std::string (*to_toml)(const Config&), Config* config,
                          std::optional<coordinator::ResumeRequest<Config>>* asked) {
  if (flags.resume) {
    auto request = ResumeRequestOf(flags, resolve);
    if (!request.ok()) return request.status();
    *asked = std::move(*request);
    return Status::Ok();
  }
  auto resolved = SaveNewRunConfig(resolve(flags), run_dir, to_toml);
  if (!resolved.ok()) return resolved.status();
  *config = std::move(*resolved);
  return Status::Ok();
}

}  // namespace strider::app
