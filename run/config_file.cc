#include "run/config_file.h"

#include "config/es_settings.h"
#include "run/settings_toml.h"

namespace strider::run {

namespace tk = toml_keys;

const tk::Keys<config::EsConfig>& EsConfigKeys() {
  static const tk::Keys<config::EsConfig> keys = tk::KeysOf(config::EsSettings());
  return keys;
}

StatusOr<config::EsConfig> LoadEsConfigFile(const std::string& path, config::EsConfig c) {
  auto text = tk::ReadConfigText(path, kMaxConfigBytes);
  if (!text.ok()) return text.status();
  return ParseEsConfig(*text, path, std::move(c));
}

StatusOr<config::EsConfig> ParseEsConfig(std::string_view text, const std::string& path,
                                         config::EsConfig c) {
  return tk::ApplyValidated(text, path, EsConfigKeys(), std::move(c), kMaxConfigBytes,
                            config::ValidateEsConfig);
}

std::string EsConfigToToml(const config::EsConfig& c) {
  return tk::SettingsToToml(c, config::EsSettings(),
                            "# strider ES run configuration (keys: see config/es_config.h)\n");
}

}  // namespace strider::run
