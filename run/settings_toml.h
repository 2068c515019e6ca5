// A run configuration's TOML file by its settings table (config/settings.h):
// the reader's keys (one setter a setting, by the member's type:
// run/toml_keys.h) and the writer's lines, in the table's order, each
// setting left out where it does not apply or, if the table says so, where
// it holds its default (so that the files of runs without a newer key stay as
// they were).
#pragma once

#include <charconv>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

#include "config/settings.h"
#include "run/toml_keys.h"

namespace strider::run::toml_keys {

// The reader's keys of `table`.
template <typename C>
Keys<C> KeysOf(const config::Settings<C>& table) {
  Keys<C> keys;
  for (const config::Setting<C>& s : table) {
    Setter<C> setter = std::visit(
        [&s](auto m) -> Setter<C> {
          using T = std::decay_t<decltype(std::declval<C>().*m)>;
          if constexpr (std::is_same_v<T, bool>) {
            return Bool(m);
          } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
            return OptionalBool(m);
          } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t>) {
            return Int(m);
          } else if constexpr (std::is_same_v<T, uint32_t>) {
            return Obstacles(m);
          } else if constexpr (std::is_same_v<T, double>) {
            return Real(m);
          } else if constexpr (std::is_same_v<T, std::vector<int>>) {
            return IntList(m, s.min_entries > 0, static_cast<size_t>(s.max_entries),
                           static_cast<int>(s.range.lo), static_cast<int>(s.range.hi));
          } else {
            return Choice(
                m,
                +[](std::string_view name) { return ValueOf(config::EnumTraits<T>::names, name); },
                config::EnumTraits<T>::choices);
          }
        },
        s.member);
    keys.emplace(s.key, std::move(setter));
  }
  return keys;
}

// The TOML form of setting `s`'s value in `c`: 3, 0.02, true, [40, 40],
// "lstm", ["stump", "pit"].
template <typename C>
std::string SettingToToml(const config::Setting<C>& s, const C& c) {
  return std::visit(
      [&c](auto m) -> std::string {
        using T = std::decay_t<decltype(c.*m)>;
        const T& v = c.*m;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
          return v.value_or(false) ? "true" : "false";
        } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, uint32_t>) {
          return ObstaclesToToml(v);
        } else if constexpr (std::is_same_v<T, double>) {
          // The shortest text that reads back to the same bits (0.05, not
          // 0.050000000000000003), fixed from 1e-4 on and scientific below
          // (1e-05), as Python's repr writes it.
          char text[64];
          const double a = v < 0 ? -v : v;
          const auto format = (a == 0 || (a >= 1e-4 && a < 1e16)) ? std::chars_format::fixed
                                                                  : std::chars_format::scientific;
          const auto end = std::to_chars(text, text + sizeof text, v, format).ptr;
          return std::string(text, end);
        } else if constexpr (std::is_same_v<T, std::vector<int>>) {
          return IntsToToml(v);
        } else {
          std::string quoted = "\"";
          quoted.append(NameOf(config::EnumTraits<T>::names, v)).append("\"");
          return quoted;
        }
      },
      s.member);
}

// Whether a saved file has setting `s` of `c`.
template <typename C>
bool Saved(const config::Setting<C>& s, const C& c) {
  if (s.applies && !s.applies(c)) return false;
  if (s.toml_unless_default && config::IsDefault(s, c)) return false;
  return true;
}

// `header` (a comment line), then "key = value" for each saved setting.
template <typename C>
std::string SettingsToToml(const C& c, const config::Settings<C>& table, const char* header) {
  std::string out = header;
  for (const config::Setting<C>& s : table) {
    if (Saved(s, c)) out.append(s.key).append(" = ").append(SettingToToml(s, c)).append("\n");
  }
  return out;
}

// "hardcore=true population=256 sigma=0.02 ...": the settings of `c` that
// differ from the defaults, for a run's first lines ("defaults" if none).
template <typename C>
std::string DescribeSettings(const C& c, const config::Settings<C>& table) {
  std::string out;
  for (const config::Setting<C>& s : table) {
    if (config::IsDefault(s, c) || (s.applies && !s.applies(c))) continue;
    if (!out.empty()) out += ' ';
    out.append(s.key).append("=");
    if (const auto* d = std::get_if<double C::*>(&s.member)) {
      char buf[32];  // the shortest that reads back the same: 0.03, not 0.029999999999999999
      const auto end = std::to_chars(buf, buf + sizeof buf, c.**d).ptr;
      out.append(buf, end);
    } else {
      out.append(SettingToToml(s, c));
    }
  }
  return out.empty() ? "defaults" : out;
}

}  // namespace strider::run::toml_keys
