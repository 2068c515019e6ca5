// A run configuration to and from its wire message, by its settings table
// (config/settings.h): each setting in the field its wire_tag names, in its
// WireForm, through protobuf reflection (a config crosses the wire once per
// peer, so its cost is not on any hot path). What arrives is untrusted: a
// list is bounded before it is copied, a number beyond int becomes -1 (which
// validation refuses), and an enum value this strider does not know is
// refused naming the key.
#pragma once

#include <cassert>
#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "base/status.h"
#include "config/settings.h"

namespace strider::proto {

namespace settings_wire_internal {

using google::protobuf::FieldDescriptor;

// Whether a C++ value of type T can be carried in field `f`.
template <typename T>
bool Fits(const FieldDescriptor& f) {
  using CT = FieldDescriptor::CppType;
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::optional<bool>>)
    return f.cpp_type() == CT::CPPTYPE_BOOL;
  else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint32_t> ||
                     std::is_same_v<T, std::vector<int>>)
    return f.cpp_type() == CT::CPPTYPE_UINT32;
  else if constexpr (std::is_same_v<T, uint64_t>)
    return f.cpp_type() == CT::CPPTYPE_UINT64;
  else if constexpr (std::is_same_v<T, double>)
    return f.cpp_type() == CT::CPPTYPE_DOUBLE;
  else
    return f.cpp_type() == CT::CPPTYPE_ENUM;
}

}  // namespace settings_wire_internal

// The field of setting `s` in messages of type `d`; nullptr if it has none,
// or if the field's type cannot carry the setting (the test
// ConfigSettings.EveryWireFieldIsASetting keeps every table's rows right).
template <typename C>
const google::protobuf::FieldDescriptor* SettingField(const config::Setting<C>& s,
                                                      const google::protobuf::Descriptor& d) {
  if (s.wire_tag == 0) return nullptr;
  const google::protobuf::FieldDescriptor* f = d.FindFieldByNumber(s.wire_tag);
  if (f == nullptr) return nullptr;
  const bool list = f->is_repeated();
  const bool fits = std::visit(
      [&](auto m) {
        using T = std::decay_t<decltype(std::declval<C>().*m)>;
        return list == std::is_same_v<T, std::vector<int>> && settings_wire_internal::Fits<T>(*f);
      },
      s.member);
  return fits ? f : nullptr;
}

// Sets every field of `out` that a setting of `table` has, from `c`.
template <typename C>
void SettingsToWire(const C& c, const config::Settings<C>& table, google::protobuf::Message* out) {
  const google::protobuf::Reflection& r = *out->GetReflection();
  for (const config::Setting<C>& s : table) {
    if (s.wire_tag == 0) continue;
    const google::protobuf::FieldDescriptor* f = SettingField(s, *out->GetDescriptor());
    assert(f != nullptr);
    r.ClearField(out, f);
    if (s.applies && !s.applies(c)) continue;  // sent as 0
    const bool omitted = config::IsDefault(s, c) && (s.wire == config::WireForm::kOmitDefault ||
                                                     s.wire == config::WireForm::kPresence);
    if (omitted) continue;
    std::visit(
        [&](auto m) {
          using T = std::decay_t<decltype(c.*m)>;
          const T& v = c.*m;
          if constexpr (std::is_same_v<T, std::vector<int>>) {
            for (int e : v) r.AddUInt32(out, f, static_cast<uint32_t>(e));
          } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
            if (v) r.SetBool(out, f, *v);
          } else if constexpr (std::is_same_v<T, bool>) {
            r.SetBool(out, f, v);
          } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint32_t>) {
            r.SetUInt32(out, f, static_cast<uint32_t>(v));
          } else if constexpr (std::is_same_v<T, uint64_t>) {
            r.SetUInt64(out, f, v);
          } else if constexpr (std::is_same_v<T, double>) {
            r.SetDouble(out, f, v);
          } else {  // an enum: the wire's numbers are the C++ values (proto/convert.cc checks)
            r.SetEnumValue(out, f, static_cast<int>(v));
          }
        },
        s.member);
  }
}

// Reads every setting of `table` from `m` into `c` (defaults where the form
// says a field is absent), in the table's order: a setting's `needed` sees
// the settings before it. Not validated: the caller validates the whole.
template <typename C>
Status SettingsFromWire(const google::protobuf::Message& m, const config::Settings<C>& table,
                        C* c) {
  const C& defaults = config::DefaultsOf<C>();
  const google::protobuf::Reflection& r = *m.GetReflection();
  for (const config::Setting<C>& s : table) {
    if (s.wire_tag == 0) continue;
    const google::protobuf::FieldDescriptor* f = SettingField(s, *m.GetDescriptor());
    assert(f != nullptr);
    Status st = std::visit(
        [&](auto p) -> Status {
          using T = std::decay_t<decltype(c->*p)>;
          T& v = c->*p;
          // Beyond int: -1, which validation refuses.
          auto to_int = [](uint32_t x) { return x > 0x7fffffffu ? -1 : static_cast<int>(x); };
          if constexpr (std::is_same_v<T, std::vector<int>>) {
            const int n = r.FieldSize(m, f);
            if (n > s.max_entries) {
              return Status::CorruptData(std::string("config: ") + s.key + " has " +
                                         std::to_string(n) + " entries; at most " +
                                         std::to_string(s.max_entries));
            }
            v.clear();
            for (int k = 0; k < n; ++k) v.push_back(to_int(r.GetRepeatedUInt32(m, f, k)));
            return Status::Ok();
          } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
            v = r.HasField(m, f) ? std::optional<bool>(r.GetBool(m, f)) : defaults.*p;
            return Status::Ok();
          } else {
            if (s.wire == config::WireForm::kPresence && !r.HasField(m, f)) {
              v = defaults.*p;
              return Status::Ok();
            }
            int64_t raw = 0;  // as the wire has it, for the zero rules
            if constexpr (std::is_same_v<T, bool>) {
              v = r.GetBool(m, f);
              raw = v ? 1 : 0;
            } else if constexpr (std::is_same_v<T, int>) {
              raw = r.GetUInt32(m, f);
              v = to_int(r.GetUInt32(m, f));
            } else if constexpr (std::is_same_v<T, uint32_t>) {
              v = r.GetUInt32(m, f);
              raw = v;
            } else if constexpr (std::is_same_v<T, uint64_t>) {
              v = r.GetUInt64(m, f);
              raw = v != 0;
            } else if constexpr (std::is_same_v<T, double>) {
              v = r.GetDouble(m, f);
              raw = v != 0;
            } else {  // an enum: the wire's are open, any number may arrive
              const int e = r.GetEnumValue(m, f);
              if (NameOf(config::EnumTraits<T>::names, static_cast<T>(e), nullptr) == nullptr) {
                return Status::CorruptData(
                    std::string("config: ") + s.key + " " + std::to_string(e) + " is unknown (" +
                    config::EnumTraits<T>::choices +
                    " are); the peer or file is from a newer strider: upgrade this one");
              }
              v = static_cast<T>(e);
              raw = e;
            }
            const bool zero_is_default =
                s.wire == config::WireForm::kOmitDefault ||
                (s.wire == config::WireForm::kZeroIsDefault && !(s.needed && s.needed(*c)));
            if (raw == 0 && zero_is_default) v = defaults.*p;
            return Status::Ok();
          }
        },
        s.member);
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace strider::proto
