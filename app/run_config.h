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
#include "config/config_kind.h"
#include "coordinator/run_start.h"
#include "run/config_file.h"
#include "run/run_files.h"

namespace strider::app {

// Defaults <- the --config file's keys <- the flags, validated: the run's
// configuration of kind Config (config::EsConfig, config::A3cConfig).
// `file_keys`, if given, receives the keys the --config file sets.
template <typename Config>
StatusOr<Config> ResolveRunConfig(const EsFlags& shared,
                                  std::set<std::string>* file_keys = nullptr) {
  Config c;
  if (!shared.config_file.empty()) {
    auto loaded = run::LoadConfigFile(shared.config_file, c, file_keys);
    if (!loaded.ok()) return loaded.status();
    c = *loaded;
  }
  if (Status s = ApplySettingFlags(shared.settings, &c); !s.ok()) return s;
  if (Status s = config::kKind<Config>.validate(c); !s.ok()) return s;
  return c;
}

// What a --resume command asks of the run's configuration (none if it gives
// no --config and no setting flag): the config they give, resolved as a new
// run's would be, and the keys they name. The server holds it against the
// checkpoint's (coordinator::ApplyResumeRequest).
template <typename Config>
StatusOr<std::optional<coordinator::ResumeRequest<Config>>> ResumeRequestOf(const EsFlags& shared) {
  if (shared.config_file.empty() && shared.settings.given.empty()) {
    return std::optional<coordinator::ResumeRequest<Config>>();
  }
  coordinator::ResumeRequest<Config> asked;
  auto config = ResolveRunConfig<Config>(shared, &asked.keys);
  if (!config.ok()) return config.status();
  asked.config = *config;
  for (const auto& given : shared.settings.given) asked.keys.insert(given.first);
  return std::optional(std::move(asked));
}

// The run's configuration as the flags give it: on a new run the resolved
// one, saved as RUN_DIR/config.toml, into `*config`; on --resume what the
// command asks of the saved one (ResumeRequestOf) into `*asked`.
template <typename Config>
Status RunConfigFromFlags(const EsFlags& flags, const std::string& run_dir, Config* config,
                          std::optional<coordinator::ResumeRequest<Config>>* asked) {
  if (flags.resume) {
    auto request = ResumeRequestOf<Config>(flags);
    if (!request.ok()) return request.status();
    *asked = std::move(*request);
    return Status::Ok();
  }
  auto resolved = ResolveRunConfig<Config>(flags);
  if (!resolved.ok()) return resolved.status();
  if (Status s = run::WriteFileAtomically(run_dir + "/config.toml", run::ConfigToToml(*resolved));
      !s.ok()) {
    return s;
  }
  *config = std::move(*resolved);
  return Status::Ok();
}

}  // namespace strider::app
