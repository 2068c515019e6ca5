#pragma once
// One table of an enum's names, read both ways: the name of a value (for logs,
// tables and --jsonl) and the value of a name (for flags and config files), so
// that a name is written once. Header-only and dependency-free, like
// base/status.h: the bottom layer, which every other folder may include.

#include <cstddef>
#include <optional>
#include <string_view>

namespace strider {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table`, or `unknown` where the table has none.
template <typename E, std::size_t N>
constexpr const char* NameOf(const EnumName<E> (&table)[N], E value,
                             const char* unknown = "unknown") {
  for (const EnumName<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return unknown;
}

// The value named `name` in `table`, or nullopt.
template <typename E, std::size_t N>
constexpr std::optional<E> ValueOf(const EnumName<E> (&table)[N], std::string_view name) {
  for (const EnumName<E>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

}  // namespace strider
