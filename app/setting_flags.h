// The command-line flags of the settings tables (config/settings.h): one
// --key-with-dashes for each setting a table marks as a flag, with the
// table's help, each name registered once however many tables have it.
// What was given is kept as text and applied after the --config file by the
// run's own table, through the same setter as a file's key, so a flag and a
// key take the same values and refuse the same ones. A flag of the other
// algorithm is an error that lists the run's own, never silently ignored.
#pragma once

#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "base/status.h"
#include "config/config_kind.h"
#include "config/settings.h"
#include "run/config_file.h"
#include "run/settings_toml.h"

namespace strider::app {

struct SettingFlags {
  std::map<std::string, std::string> given;  // key -> the flag's text ("true" for a switch)
};

// "INT", "FLOAT", "{mlp,lstm,mixture}": how --help names a flag's value.
template <typename C>
std::string TypeName(const config::Setting<C>& s) {
  return std::visit(
      [](auto m) -> std::string {
        using T = std::decay_t<decltype(std::declval<C>().*m)>;
        if constexpr (std::is_same_v<T, int>) return "INT";
        if constexpr (std::is_same_v<T, uint64_t>) return "UINT";
        if constexpr (std::is_same_v<T, double>) return "FLOAT";
        if constexpr (config::kIsSettingEnum<T>) {
          std::string names;
          for (const auto& e : config::EnumTraits<T>::names)
            names.append(names.empty() ? "{" : ",").append(e.name);
          return names + "}";
        }
        return "TEXT";
      },
      s.member);
}

// Adds the flags of `table` that `cmd` does not have yet, in `group` (empty:
// the command's own).
template <typename C>
void AddSettingFlags(CLI::App* cmd, const config::Settings<C>& table, SettingFlags* f,
                     const std::string& group = "") {
  for (const config::Setting<C>& s : table) {
    const std::string name = config::FlagName(s.key);
    if (!s.flag || cmd->get_option_no_throw(name) != nullptr) continue;
    const std::string key = s.key;
    const bool is_switch = std::holds_alternative<bool C::*>(s.member);
    CLI::Option* o = is_switch
                         ? cmd->add_flag_callback(
                               name, [f, key] { f->given[key] = "true"; }, s.help)
                         : cmd->add_option_function<std::string>(
                               name, [f, key](const std::string& v) { f->given[key] = v; }, s.help);
    if (!is_switch) o->type_name(TypeName(s));
    if (!group.empty()) o->group(group);
  }
}

// The flags of `table`, for an error's list: "--seed, --hardcore, ...".
template <typename C>
std::string FlagList(const config::Settings<C>& table) {
  std::string out;
  for (const config::Setting<C>& s : table)
    if (s.flag) out += (out.empty() ? "" : ", ") + config::FlagName(s.key);
  return out;
}

// The given flags onto `c` by its kind's table (config/config_kind.h), each
// through its key's setter, the one its config file reader applies
// (run::ConfigKeys). A flag the table lacks, or does not make a flag, is an
// error that names the other kind and lists the run's own flags.
template <typename C>
Status ApplySettingFlags(const SettingFlags& f, C* c) {
  const config::ConfigKind<C>& kind = config::kKind<C>;
  const config::Settings<C>& table = kind.table();
  const run::toml_keys::Keys<C>& setters = run::ConfigKeys<C>();
  for (const auto& [key, text] : f.given) {
    const config::Setting<C>* s = config::FindSetting(table, key);
    if (s == nullptr || !s->flag) {
      return Status::InvalidArgument(
          config::FlagName(key) + " is an " + kind.other + " flag; " + kind.name + " runs take " +
          FlagList(table) + " (or a --config file with the keys of " + kind.keys_doc + ")");
    }
    // The text as a TOML value: a name (an enum's, an obstacle list's) is quoted.
    const bool quoted = std::visit(
        [](auto m) {
          using T = std::decay_t<decltype(std::declval<C>().*m)>;
          return config::kIsSettingEnum<T>;
        },
        s->member);
    const std::string value = quoted ? "\"" + text + "\"" : text;
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      return Status::InvalidArgument(config::FlagName(key) + " " + text + ": not a valid " +
                                     TypeName(*s));
    }
    if (auto err = setters.at(key)(*parsed.get("v"), *c))
      return Status::InvalidArgument(config::FlagName(key) + " " + text + ": " + *err);
  }
  return Status::Ok();
}

}  // namespace strider::app
