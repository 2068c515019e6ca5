#include "parity/parity_rng.h"

#include "base/str_format.h"

#include <cstdio>

namespace strider::parity {
namespace {

std::string Hex64(uint64_t v) { return StrFormat("%016llx", static_cast<unsigned long long>(v)); }

std::string Hex128(env::uint128 v) {
  return Hex64(static_cast<uint64_t>(v >> 64)) + Hex64(static_cast<uint64_t>(v));
}

// A golden hex string, lower-cased, validated as at most `digits` hex digits
// and left-padded with zeros to exactly that many.
std::string NormalizedHex(const Field& f, size_t digits) {
  std::string s = f.Str();
  if (!f.ok()) return {};
  if (s.rfind("0x", 0) == 0) s.erase(0, 2);
  if (s.empty() || s.size() > digits) {
    f.Error("expected at most " + std::to_string(digits) + " hex digits, got '" + s + "'");
    return {};
  }
  for (char& c : s) {
    if (c >= 'A' && c <= 'F') c = static_cast<char>(c - 'A' + 'a');
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      f.Error("not a hex string: '" + f.Str() + "'");
      return {};
    }
  }
  return std::string(digits - s.size(), '0') + s;
}

void ExpectHex(CheckGroup& group, const std::string& ours, const Field& golden) {
  const std::string want = NormalizedHex(golden, ours.size());
  if (!golden.ok() || want.empty()) return;
  group.Expect(ours == want, golden.Where() + ": ours " + ours + ", golden " + want);
}

}  // namespace

void ExpectPcgState(CheckGroup& group, const env::Pcg64State& ours, const Field& golden) {
  ExpectHex(group, Hex128(ours.state), golden["state_hex"]);
  ExpectHex(group, Hex128(ours.inc), golden["inc_hex"]);
  group.ExpectBool(ours.has_uint32, golden["has_uint32"]);
  group.ExpectInt(ours.uinteger, golden["uinteger"]);
}

void ExpectGeneratorCall(CheckGroup& group, env::Generator& rng, const Field& call) {
  const std::string method = call[0].Str();
  if (!call.ok() || method.empty()) return;
  if (method == "uniform") {
    const double low = call[1].F64(), high = call[2].F64();
    if (!call[1].ok() || !call[2].ok()) return;
    group.ExpectF64(rng.Uniform(low, high), call[3]);
  } else if (method == "random") {
    group.ExpectF64(rng.Random(), call[3]);
  } else if (method == "integers") {
    const int64_t low = call[1].Int(), high = call[2].Int();
    if (!call[1].ok() || !call[2].ok()) return;
    if (!(low < high && high - low <= 0xffffffffll)) {
      call.Error("integers(" + std::to_string(low) + ", " + std::to_string(high) +
                 ") needs low < high and high - low < 2^32");
      return;
    }
    group.ExpectInt(rng.Integers(low, high), call[3]);
  } else {
    call[0].Error("unknown Generator method '" + method + "' (uniform, integers or random)");
  }
}

void CheckRngCase(const Field& root, CaseReport& report) {
  CheckGroup& g = report.Group("rng");
  const uint64_t seed = root["seed"].UInt();
  report.label = "seed=" + std::to_string(seed);
  if (!root["seed"].ok()) return;

  if (root.Has("seed_words_u32")) {
    const Field words = root["seed_words_u32"];
    std::vector<uint32_t> ours;
    for (uint64_t s = seed; ours.empty() || s != 0; s >>= 32) {
      ours.push_back(static_cast<uint32_t>(s));
    }
    if (words.ExpectSize(ours.size())) {
      for (size_t k = 0; k < ours.size(); ++k) g.ExpectInt(ours[k], words[k]);
    }
  }
  const env::SeedSequence seq(seed);
  const Field pool = root["seed_sequence_pool"];
  if (pool.ExpectSize(4)) {
    for (size_t k = 0; k < 4; ++k) g.ExpectInt(seq.pool()[k], pool[k]);
  }
  const Field state = root["generate_state_u64x4"];
  if (state.ExpectSize(4)) {
    const auto words = seq.GenerateState64x4();
    for (size_t k = 0; k < 4; ++k) ExpectHex(g, Hex64(words[k]), state[k]);
  }
  env::Pcg64 bits(seq);
  ExpectPcgState(g, bits.state(), root["pcg64_initial"]);
  const Field first8 = root["next64_first8"];
  const size_t n = first8.Size();
  for (size_t k = 0; k < n; ++k) ExpectHex(g, Hex64(bits.Next64()), first8[k]);

  env::Generator rng(seed);
  const Field calls = root["call_sequence"];
  const size_t ncalls = calls.Size();
  for (size_t k = 0; k < ncalls; ++k) ExpectGeneratorCall(g, rng, calls[k]);
}

}  // namespace strider::parity
