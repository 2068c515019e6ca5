#include "app/run_config.h"

#include <toml++/toml.h>

#include "config/size_limits.h"
#include "run/toml_keys.h"

namespace strider::app {

std::set<std::string> ConfigFileKeys(const std::string& path) {
  std::set<std::string> keys;
  auto text = run::toml_keys::ReadConfigText(path, config::kMaxConfigBytes);
  if (!text.ok()) return keys;
  try {  // the file parsed once already (ResolveRunConfig); no error escapes here
    for (const auto& [key, node] : toml::parse(*text, path)) keys.emplace(key.str());
  } catch (const toml::parse_error&) {
  }
  return keys;
}

}  // namespace strider::app
