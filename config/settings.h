// A run configuration's settings, each declared once: its key (the TOML key,
// and the flag --key-with-dashes), the member it sets, its wire field, its
// range, when a saved file and the wire carry it, and its help. One table per
// algorithm (config/es_settings.h, config/a3c_settings.h) and one of the
// policy keys both share (config/policy_settings.h); the TOML reader and
// writer (run/toml_keys.h), the wire conversion (proto/settings_wire.h), the
// flags (app/setting_flags.h), the range checks (CheckSettings) and the run's
// start line (DescribeSettings) iterate them, so that adding a key is one
// row, plus a member and a wire field.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "base/status.h"
#include "base/str_format.h"
#include "common/obs_transform.h"
#include "common/policy_spec.h"
#include "common/units.h"
#include "env/terrain.h"

namespace strider::config {

// The value a setting holds, by the member's type. uint32_t members are
// obstacle masks (env::kStumpBit | kStairsBit | kPitBit; TOML: a list of
// names); enum members are named by their EnumTraits.
template <typename C>
using SettingMember =
    std::variant<bool C::*, int C::*, uint32_t C::*, uint64_t C::*, double C::*,
                 std::optional<bool> C::*, std::vector<int> C::*, common::PolicyKind C::*,
                 common::Activation C::*, common::MeanOutput C::*, common::ObsTransform C::*>;

// A number's allowed values (a list's: each entry's): [lo, hi], either end
// open; `zero_means`: 0 is allowed too, and means this ("never").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  const char* zero_means = nullptr;
  const char* note = "";  // after the interval in the error: " (0 = never)"
};
inline Range Closed(double lo, double hi, const char* note = "") {
  return Range{.lo = lo, .hi = hi, .note = note};
}
inline Range AtLeast(double lo, const char* note = "") { return Range{.lo = lo, .note = note}; }

// How a setting's wire field carries it (proto/settings_wire.h).
enum class WireForm {
  kPlain,        // as it is (a proto3 scalar: 0, false and empty are absent)
  kOmitDefault,  // the default is sent as 0, and 0 is read as the default
  // Sent as it is; a 0 (from older writers, which had no such field) is read
  // as the default, unless `needed` says the config must carry it.
  kZeroIsDefault,
  kPresence,  // an `optional` field: cleared at the default, absent read as the default
};

template <typename C>
struct Setting {
  const char* key;  // the TOML key; the flag is --key with '-' for '_'
  SettingMember<C> member;
  int wire_tag = 0;  // its field number in the config's wire message; 0 = none
  WireForm wire = WireForm::kPlain;
  Range range = {};
  // Lists: how many entries (each in `range`).
  int min_entries = 0, max_entries = 8;
  // Whether the setting applies to `c` (empty: always). Where it does not, a
  // saved file leaves it out and the wire sends 0.
  std::function<bool(const C&)> applies = {};
  // kZeroIsDefault: whether `c` must carry it (a 0 read then stays 0, and is
  // refused), rather than taking the default.
  std::function<bool(const C&)> needed = {};
  bool toml_unless_default = false;  // a saved file has it only where it is not the default
  const char* help = "";
  bool flag = false;  // also a command-line flag
  // It sets what a run measures and when (evaluations, checkpoints,
  // heartbeats), never what it trains: a --resume may change it
  // (coordinator::ApplyResumeRequest).
  bool on_resume = false;
};

template <typename C>
using Settings = std::vector<Setting<C>>;

// --- Enums: their names both ways, as files and flags spell them ---
template <typename E>
struct EnumTraits;
template <>
struct EnumTraits<common::PolicyKind> {
  static constexpr const auto& names = common::kPolicyKindNames;
  static constexpr const char* choices = common::kPolicyKindChoices;
};
template <>
struct EnumTraits<common::Activation> {
  static constexpr const auto& names = common::kActivationNames;
  static constexpr const char* choices = common::kActivationChoices;
};
template <>
struct EnumTraits<common::MeanOutput> {
  static constexpr const auto& names = common::kMeanOutputNames;
  static constexpr const char* choices = common::kMeanOutputChoices;
};
template <>
struct EnumTraits<common::ObsTransform> {
  static constexpr const auto& names = common::kObsTransformNames;
  static constexpr const char* choices = common::kObsTransformChoices;
};
template <typename E>
inline constexpr bool kIsSettingEnum =
    std::is_same_v<E, common::PolicyKind> || std::is_same_v<E, common::Activation> ||
    std::is_same_v<E, common::MeanOutput> || std::is_same_v<E, common::ObsTransform>;

// "--key-with-dashes" of a key.
inline std::string FlagName(std::string_view key) {
  std::string flag = "--";
  for (char ch : key) flag += ch == '_' ? '-' : ch;
  return flag;
}

// The setting of `key` in `table`, or nullptr.
template <typename C>
const Setting<C>* FindSetting(const Settings<C>& table, std::string_view key) {
  for (const Setting<C>& s : table)
    if (key == s.key) return &s;
  return nullptr;
}

// Whether `a` and `b` hold the same value of setting `s`.
template <typename C>
bool SameValue(const Setting<C>& s, const C& a, const C& b) {
  return std::visit([&](auto m) { return a.*m == b.*m; }, s.member);
}

// A default-built C, built once: where each setting's default is read.
template <typename C>
const C& DefaultsOf() {
  static const C defaults{};
  return defaults;
}

// Whether `c` holds setting `s`'s default.
template <typename C>
bool IsDefault(const Setting<C>& s, const C& c) {
  return SameValue(s, c, DefaultsOf<C>());
}

// "[lo, hi]", "(0, 10)", ">= 1": a range as its errors write it.
inline std::string RangeText(const Range& r) {
  auto num = [](double v) {
    if (std::abs(v) < 1e15 && v == std::floor(v)) {
      return StrFormat("%lld", static_cast<long long>(v));
    }
    return StrFormat("%g", v);
  };
  if (std::isinf(r.hi)) return (r.lo_open ? "> " : ">= ") + num(r.lo);
  return std::string(r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) +
         (r.hi_open ? ")" : "]");
}

inline bool InRange(const Range& r, double v) {
  if (r.zero_means != nullptr && v == 0) return true;
  const bool above = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below = r.hi_open ? v < r.hi : v <= r.hi;
  return above && below;  // false for NaN
}

// "config: KEY must be in [lo, hi] (note)" for a value out of its range.
inline Status OutOfRange(const char* key, const Range& r, const char* what = "") {
  std::string m = std::string("config: ") + what + key + " must be ";
  if (r.zero_means != nullptr) m += std::string("0 (") + r.zero_means + ") or ";
  m += std::isinf(r.hi) ? RangeText(r) : "in " + RangeText(r);
  return Status::InvalidArgument(m + r.note);
}

// Each setting of `c` within its range (numbers), its entry count and
// entries' range (lists), and a named value (enums); the first one that is
// not, named with its range.
template <typename C>
Status CheckSettings(const C& c, const Settings<C>& table) {
  for (const Setting<C>& s : table) {
    Status st = std::visit(
        [&](auto m) -> Status {
          using T = std::decay_t<decltype(c.*m)>;
          const T& v = c.*m;
          if constexpr (std::is_same_v<T, std::vector<int>>) {
            const int n = static_cast<int>(v.size());
            if (n < s.min_entries || n > s.max_entries) {
              return Status::InvalidArgument(
                  std::string("config: ") + s.key + " must list " +
                  (s.min_entries > 0 ? std::to_string(s.min_entries) + " to " : "at most ") +
                  std::to_string(s.max_entries) + " entries" + s.range.note);
            }
            for (int e : v)
              if (!InRange(s.range, e)) return OutOfRange(s.key, s.range, "each entry of ");
          } else if constexpr (kIsSettingEnum<T>) {
            if (NameOf(EnumTraits<T>::names, v, nullptr) == nullptr) {
              return Status::InvalidArgument(std::string("config: ") + s.key + " must be " +
                                             EnumTraits<T>::choices);
            }
          } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t> ||
                               std::is_same_v<T, double>) {
            if (!InRange(s.range, static_cast<double>(v))) return OutOfRange(s.key, s.range);
          }
          return Status::Ok();
        },
        s.member);
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace strider::config
