// Reading a flat TOML run configuration into a config struct: a table of
// known keys, each with a setter that checks the value's type, and one
// function that parses the text within a size limit and applies the keys.
// Unknown keys are errors, so a typo never silently trains with a default.
// Shared by the ES and A3C configuration files.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "base/status.h"
#include "env/terrain.h"

namespace strider::run::toml_keys {

template <typename C>
using Setter = std::function<std::optional<std::string>(const toml::node&, C&)>;
template <typename C>
using Keys = std::map<std::string, Setter<C>>;

template <typename C, typename T>
Setter<C> Int(T C::*field) {
  return [field](const toml::node& n, C& c) -> std::optional<std::string> {
    // Integers only: toml++ converts a float like 4e22 to int64_t without a
    // range check (undefined behaviour; found by fuzz/config_fuzz.cc).
    const auto v = n.is_integer() ? n.value<int64_t>() : std::nullopt;
    if (!v) return "must be an integer";
    if (*v < 0) return "must not be negative";
    // Not narrowed: 4294967298 must not become population 2.
    if (static_cast<uint64_t>(*v) > static_cast<uint64_t>(std::numeric_limits<T>::max()))
      return "must be at most " + std::to_string(std::numeric_limits<T>::max());
    c.*field = static_cast<T>(*v);
    return std::nullopt;
  };
}

template <typename C>
Setter<C> Real(double C::*field) {
  return [field](const toml::node& n, C& c) -> std::optional<std::string> {
    const auto v = n.value<double>();
    if (!v) return "must be a number";
    c.*field = *v;
    return std::nullopt;
  };
}

template <typename C>
Setter<C> Bool(bool C::*field) {
  return [field](const toml::node& n, C& c) -> std::optional<std::string> {
    if (!n.is_boolean()) return "must be true or false";
    c.*field = *n.value<bool>();
    return std::nullopt;
  };
}

// true or false into an optional (unset unless the key is given).
template <typename C>
Setter<C> OptionalBool(std::optional<bool> C::*field) {
  return [field](const toml::node& n, C& c) -> std::optional<std::string> {
    if (!n.is_boolean()) return "must be true or false";
    c.*field = *n.value<bool>();
    return std::nullopt;
  };
}

// A string naming an enum value: `parse` maps a name to its value (nullopt
// for an unknown one); `choices` lists the names for the error.
template <typename C, typename E>
Setter<C> Choice(E C::*field, std::optional<E> (*parse)(std::string_view), const char* choices) {
  return [field, parse, choices](const toml::node& n, C& c) -> std::optional<std::string> {
    const auto v = n.value<std::string>();
    const auto e = (v && n.is_string()) ? parse(*v) : std::nullopt;
    if (!e) return std::string("must be ") + choices;
    c.*field = *e;
    return std::nullopt;
  };
}

// A list of at most `most` integers in [lo, hi], and at least one if
// `nonempty`.
template <typename C>
Setter<C> IntList(std::vector<int> C::*field, bool nonempty, size_t most, int lo, int hi) {
  return [=](const toml::node& n, C& c) -> std::optional<std::string> {
    const toml::array* a = n.as_array();
    if (a == nullptr || (nonempty && a->empty()) || a->size() > most) {
      return std::string("must be a list of ") + (nonempty ? "1 to " : "at most ") +
             std::to_string(most) + " sizes";
    }
    (c.*field).clear();
    for (const auto& e : *a) {
      const auto v = e.is_integer() ? e.value<int64_t>() : std::nullopt;
      if (!v || *v < lo || *v > hi)
        return "sizes must be integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      (c.*field).push_back(static_cast<int>(*v));
    }
    return std::nullopt;
  };
}

// The TOML form of a list of integers: [1, 2, 3].
inline std::string IntsToToml(const std::vector<int>& v) {
  std::string out = "[";
  for (size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + std::to_string(v[k]);
  return out + "]";
}

// A non-empty list of obstacle kind names ("stump", "stairs", "pit"), each at
// most once, as an env::TerrainOptions mask.
template <typename C>
Setter<C> Obstacles(uint32_t C::*field) {
  return [field](const toml::node& n, C& c) -> std::optional<std::string> {
    const toml::array* a = n.as_array();
    const std::string want = R"(must be a list of one or more of "stump", "stairs", "pit")";
    if (a == nullptr || a->empty()) return want;
    uint32_t mask = 0;
    for (const auto& e : *a) {
      const auto name = e.value<std::string>();
      const auto bit = name ? env::ObstacleBitFromName(*name) : std::nullopt;
      if (!bit) return want;
      if (mask & *bit) return "names \"" + *name + "\" twice";
      mask |= *bit;
    }
    c.*field = mask;
    return std::nullopt;
  };
}

// The TOML form of an obstacle mask: ["stump", "stairs", "pit"].
inline std::string ObstaclesToToml(uint32_t mask) {
  std::string out = "[";
  for (uint32_t bit : {env::kStumpBit, env::kStairsBit, env::kPitBit}) {
    if ((mask & bit) == 0) continue;
    if (out.size() > 1) out += ", ";
    out += '"';
    out += env::ObstacleMaskName(bit);
    out += '"';
  }
  return out + "]";
}

// Parses `text` (at most max_bytes) and applies its keys on top of `c`;
// `name` labels the errors; `given`, if not null, receives the keys applied.
template <typename C>
StatusOr<C> Apply(std::string_view text, const std::string& name, const Keys<C>& keys, C c,
                  size_t max_bytes, std::set<std::string>* given = nullptr) {
  if (text.size() > max_bytes) {
    return Status::InvalidArgument("config " + name + " is larger than " +
                                   std::to_string(max_bytes) + " bytes");
  }
  toml::table table;
  try {  // this toml++ build reports syntax errors by exception; none escapes here
    table = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "config " << name << ":" << e.source().begin.line << ": " << e.description();
    return Status::InvalidArgument(msg.str());
  }
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    auto it = keys.find(k);
    if (it == keys.end()) {
      std::string known;
      for (const auto& [known_key, setter] : keys) known += (known.empty() ? "" : ", ") + known_key;
      return Status::InvalidArgument("config " + name + ": unknown key '" + k +
                                     "'; known keys: " + known);
    }
    if (auto err = it->second(node, c))
      return Status::InvalidArgument("config " + name + ": " + k + " " + *err);
    if (given != nullptr) given->insert(k);
  }
  return c;
}

// Apply, then `validate` on the result; a validation error names the file.
template <typename C>
StatusOr<C> ApplyValidated(std::string_view text, const std::string& name, const Keys<C>& keys, C c,
                           size_t max_bytes, Status (*validate)(const C&),
                           std::set<std::string>* given = nullptr) {
  auto parsed = Apply(text, name, keys, std::move(c), max_bytes, given);
  if (!parsed.ok()) return parsed;
  if (Status s = validate(*parsed); !s.ok()) {
    return Status::Error(s.code(), s.message() + " (in " + name + ")");
  }
  return parsed;
}

// A config file's text, read with the size limit (errors name the file).
inline StatusOr<std::string> ReadConfigText(const std::string& path, size_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Status::FileError(ec, "cannot read config " + path + ": " + ec.message());
  if (size > max_bytes) {
    return Status::InvalidArgument("config " + path + " is larger than " +
                                   std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace strider::run::toml_keys
