#include "parity/parity_report.h"

#include "base/str_format.h"

#include <bit>
#include <cstdio>

namespace strider::parity {
namespace {

std::string FloatText(float v) {
  return StrFormat("%.9g (0x%08x)", static_cast<double>(v), std::bit_cast<uint32_t>(v));
}

std::string DoubleText(double v) { return StrFormat("%.17g", v); }

}  // namespace

void CheckGroup::Record(bool equal, const std::string& message_if_not) {
  ++compared_;
  if (equal) return;
  ++mismatches_;
  if (messages_.size() < kMaxMessages) messages_.push_back(message_if_not);
}

void CheckGroup::Expect(bool equal, const std::string& message) { Record(equal, message); }

void CheckGroup::ExpectF32(float ours, const Field& golden) {
  const size_t errors = golden.error_count();
  const float want = golden.F32();
  if (!golden.ok() || golden.error_count() != errors) return;
  const bool equal = std::bit_cast<uint32_t>(ours) == std::bit_cast<uint32_t>(want);
  Record(equal, equal
                    ? std::string()
                    : golden.Where() + ": ours " + FloatText(ours) + ", golden " + FloatText(want));
}

void CheckGroup::ExpectF64(double ours, const Field& golden) {
  const size_t errors = golden.error_count();
  const double want = golden.F64();
  if (!golden.ok() || golden.error_count() != errors) return;
  const bool equal = std::bit_cast<uint64_t>(ours) == std::bit_cast<uint64_t>(want);
  Record(equal,
         equal ? std::string()
               : golden.Where() + ": ours " + DoubleText(ours) + ", golden " + DoubleText(want));
}

void CheckGroup::ExpectInt(int64_t ours, const Field& golden) {
  const size_t errors = golden.error_count();
  const int64_t want = golden.Int();
  if (!golden.ok() || golden.error_count() != errors) return;
  Record(ours == want, ours == want ? std::string()
                                    : golden.Where() + ": ours " + std::to_string(ours) +
                                          ", golden " + std::to_string(want));
}

void CheckGroup::ExpectBool(bool ours, const Field& golden) {
  const size_t errors = golden.error_count();
  const bool want = golden.Bool();
  if (!golden.ok() || golden.error_count() != errors) return;
  Record(ours == want, ours == want ? std::string()
                                    : golden.Where() + ": ours " + (ours ? "true" : "false") +
                                          ", golden " + (want ? "true" : "false"));
}

void CheckGroup::ExpectStr(const std::string& ours, const Field& golden) {
  const size_t errors = golden.error_count();
  const std::string want = golden.Str();
  if (!golden.ok() || golden.error_count() != errors) return;
  Record(ours == want, ours == want
                           ? std::string()
                           : golden.Where() + ": ours '" + ours + "', golden '" + want + "'");
}

CheckGroup& CaseReport::Group(const std::string& name) {
  for (CheckGroup& g : groups) {
    if (g.name() == name) return g;
  }
  return groups.emplace_back(name);
}

bool CaseReport::exact_ok() const {
  for (const CheckGroup& g : groups) {
    if (!g.ok()) return false;
  }
  return true;
}

int64_t CaseReport::exact_compared() const {
  int64_t n = 0;
  for (const CheckGroup& g : groups) n += g.compared();
  return n;
}

int64_t CaseReport::exact_mismatches() const {
  int64_t n = 0;
  for (const CheckGroup& g : groups) n += g.mismatches();
  return n;
}

}  // namespace strider::parity
