#include "run/a3c_config_file.h"

#include "config/a3c_settings.h"
#include "run/config_file.h"
#include "run/settings_toml.h"

namespace strider::run {

using C = config::A3cConfig;
namespace tk = toml_keys;

const tk::Keys<C>& A3cConfigKeys() {
  static const tk::Keys<C> keys = tk::KeysOf(config::A3cSettings());
  return keys;
}

StatusOr<C> ParseA3cConfig(std::string_view text, const std::string& name, C base) {
  return tk::ApplyValidated(text, name, A3cConfigKeys(), std::move(base), kMaxConfigBytes,
                            config::ValidateA3cConfig);
}

StatusOr<C> LoadA3cConfigFile(const std::string& path, C base) {
  auto text = tk::ReadConfigText(path, kMaxConfigBytes);
  if (!text.ok()) return text.status();
  return ParseA3cConfig(*text, path, std::move(base));
}

std::string A3cConfigToToml(const C& c) {
  return tk::SettingsToToml(c, config::A3cSettings(),
                            "# strider A3C run configuration (keys: see config/a3c_config.h)\n");
}

}  // namespace strider::run
