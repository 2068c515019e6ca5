// Fuzz target: a run configuration file's text, through run::ParseConfig (what
// `--config F.toml` applies). Invariants: no exception escapes, a refusal is
// a Status with a message; an accepted configuration is valid, holds exactly
// the values the file gives its keys (no silent narrowing), and reads back
// the same from the TOML that `strider train` saves (run::ConfigToToml).
#include <cstring>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "config/es_settings.h"
#include "fuzz/fuzz_support.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "run/settings_toml.h"

namespace strider::fuzz {
namespace {

// Whether two TOML values are the same: numbers by their bits as doubles
// (and exactly, if both are integers), lists of names as sets (a mask keeps
// no order), other lists entry by entry.
bool SameValue(const toml::node& a, const toml::node& b) {
  if (a.is_number() && b.is_number()) {
    if (a.is_integer() && b.is_integer()) return *a.value<int64_t>() == *b.value<int64_t>();
    const double x = *a.value<double>(), y = *b.value<double>();
    return std::memcmp(&x, &y, sizeof x) == 0;
  }
  if (a.is_boolean() && b.is_boolean()) return *a.value<bool>() == *b.value<bool>();
  if (a.is_string() && b.is_string()) return *a.value<std::string>() == *b.value<std::string>();
  const toml::array* x = a.as_array();
  const toml::array* y = b.as_array();
  if (x == nullptr || y == nullptr || x->size() != y->size()) return false;
  if (!x->empty() && (*x)[0].is_string()) {
    std::set<std::string> xs, ys;
    for (const auto& e : *x) xs.insert(e.value<std::string>().value_or(""));
    for (const auto& e : *y) ys.insert(e.value<std::string>().value_or(""));
    return xs == ys && xs.size() == x->size();
  }
  for (size_t k = 0; k < x->size(); ++k)
    if (!SameValue((*x)[k], (*y)[k])) return false;
  return true;
}

// Whether the setting `key` of `c` holds the file's value `n`: its value as
// the writer spells it (run/settings_toml.h), read back, is the file's.
bool Holds(const config::EsConfig& c, const std::string& key, const toml::node& n) {
  const config::Setting<config::EsConfig>* s = config::FindSetting(config::EsSettings(), key);
  if (s == nullptr) return false;  // an unknown key was accepted
  const toml::table mine = toml::parse("v = " + run::toml_keys::SettingToToml(*s, c));
  return SameValue(*mine.get("v"), n);
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto config = run::ParseConfig<config::EsConfig>(text, "fuzz.toml", config::EsConfig{});
  if (!config.ok()) {
    STRIDER_FUZZ_CHECK(!config.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(config::ValidateEsConfig(*config).ok());
  const toml::table table =
      toml::parse(text, std::string("fuzz.toml"));  // it parsed once: no throw
  for (const auto& [key, node] : table) {
    const bool holds = Holds(*config, std::string(key.str()), node);
    if (!holds)
      std::fprintf(stderr, "key '%s' not held as written\n", std::string(key.str()).c_str());
    STRIDER_FUZZ_CHECK(holds);
  }
  config::EsConfig other;
  other.population = 2;
  other.hidden = {1};
  const auto back =
      run::ParseConfig<config::EsConfig>(run::ConfigToToml(*config), "saved.toml", other);
  STRIDER_FUZZ_CHECK(back.ok() && proto::SameConfig(*back, *config));
}

}  // namespace strider::fuzz
