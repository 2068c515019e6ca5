// A run configuration's kind (ES: EsConfig, A3C: A3cConfig) as the code that
// serves both reads it: its settings table, its rules across keys, and the
// names its messages use. The TOML file (run/config_file.h), the wire
// (proto/convert.h) and the flags (app/run_config.h) are written once over
// kKind<C>, not once per algorithm.
#pragma once

#include "base/status.h"
#include "config/a3c_settings.h"
#include "config/es_settings.h"

namespace strider::config {

template <typename C>
struct ConfigKind {
  const Settings<C>& (*table)();
  Status (*validate)(const C&);
  const char* name;      // "ES": in errors and the saved file's first line
  const char* other;     // the other kind, whose flags this run refuses
  const char* keys_doc;  // where its keys are documented
};

// Each kind's: kKind<EsConfig>, kKind<A3cConfig>.
template <typename C>
inline constexpr ConfigKind<C> kKind{};
template <>
inline constexpr ConfigKind<EsConfig> kKind<EsConfig>{EsSettings, ValidateEsConfig, "ES", "A3C",
                                                      "config/es_config.h"};
template <>
inline constexpr ConfigKind<A3cConfig> kKind<A3cConfig>{A3cSettings, ValidateA3cConfig, "A3C", "ES",
                                                        "config/a3c_config.h"};

}  // namespace strider::config
