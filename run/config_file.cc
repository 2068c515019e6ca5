#include "run/config_file.h"

#include "config/config_kind.h"
#include "config/size_limits.h"
#include "run/settings_toml.h"

namespace strider::run {

namespace tk = toml_keys;

template <typename C>
const tk::Keys<C>& ConfigKeys() {
  static const tk::Keys<C> keys = tk::KeysOf(config::kKind<C>.table());
  return keys;
}

template <typename C>
StatusOr<C> LoadConfigFile(const std::string& path, C base, std::set<std::string>* keys) {
  auto text = tk::ReadConfigText(path, config::kMaxConfigBytes);
  if (!text.ok()) return text.status();
  return ParseConfig(*text, path, std::move(base), keys);
}

template <typename C>
StatusOr<C> ParseConfig(std::string_view text, const std::string& name, C base,
                        std::set<std::string>* keys) {
  return tk::ApplyValidated(text, name, ConfigKeys<C>(), std::move(base), config::kMaxConfigBytes,
                            config::kKind<C>.validate, keys);
}

template <typename C>
std::string ConfigToToml(const C& c) {
  const config::ConfigKind<C>& kind = config::kKind<C>;
  const std::string header = std::string("# strider ") + kind.name +
                             " run configuration (keys: see " + kind.keys_doc + ")\n";
  return tk::SettingsToToml(c, kind.table(), header.c_str());
}

#define STRIDER_CONFIG_FILE(C)                                                           \
  template const tk::Keys<C>& ConfigKeys<C>();                                           \
  template StatusOr<C> LoadConfigFile<C>(const std::string&, C, std::set<std::string>*); \
  template StatusOr<C> ParseConfig<C>(std::string_view, const std::string&, C,           \
                                      std::set<std::string>*);                           \
  template std::string ConfigToToml<C>(const C&);
STRIDER_CONFIG_FILE(config::EsConfig)
STRIDER_CONFIG_FILE(config::A3cConfig)
#undef STRIDER_CONFIG_FILE

}  // namespace strider::run
