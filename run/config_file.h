// Reads an ES run configuration from a TOML file (flat keys named like the
// fields of common::EsConfig), validated; unknown keys are errors, so that a
// typo never silently trains with a default.
#pragma once

#include <string>
#include <string_view>

#include "common/es_config.h"
#include "common/size_limits.h"
#include "common/status.h"

namespace strider::run {

inline constexpr size_t kMaxConfigBytes = common::kMaxConfigBytes;  // common/size_limits.h

// Applies the keys of `path` on top of `base`.
StatusOr<common::EsConfig> LoadEsConfigFile(const std::string& path, common::EsConfig base);
// The same on a file's text; `name` labels the errors.
StatusOr<common::EsConfig> ParseEsConfig(std::string_view text, const std::string& name,
                                         common::EsConfig base);

// The TOML text of a config (what `strider train` saves as RUN_DIR/config.toml).
std::string EsConfigToToml(const common::EsConfig& c);

}  // namespace strider::run
