#include "env/rng.h"

#include <cassert>

namespace strider::env {
namespace {

constexpr uint32_t kInitA = 0x43b0d7e5u;
constexpr uint32_t kMultA = 0x931e8875u;
constexpr uint32_t kInitB = 0x8b51f9ddu;
constexpr uint32_t kMultB = 0x58f38dedu;
constexpr uint32_t kMixMultL = 0xca01f9ddu;
constexpr uint32_t kMixMultR = 0x4973f715u;
constexpr int kXShift = 16;

constexpr uint128 kPcgMultiplier =
    (static_cast<uint128>(2549297995355413924ull) << 64) | 4865540595714422341ull;

uint32_t HashMix(uint32_t value, uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  value ^= value >> kXShift;
  return value;
}

uint32_t Mix(uint32_t x, uint32_t y) {
  uint32_t r = kMixMultL * x - kMixMultR * y;
  r ^= r >> kXShift;
  return r;
}

uint64_t RotateRight(uint64_t value, unsigned rot) {
  return (value >> rot) | (value << ((-rot) & 63u));
}

}  // namespace

SeedSequence::SeedSequence(uint64_t seed) {
  // Entropy words: the seed in little-endian uint32 words ([0] for 0).
  std::array<uint32_t, 2> words{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)};
  const int n_words = (seed >> 32) != 0 ? 2 : 1;
  uint32_t hash_const = kInitA;
  for (int i = 0; i < 4; ++i) {
    pool_[i] = HashMix(i < n_words ? words[i] : 0u, hash_const);
  }
  for (int src = 0; src < 4; ++src) {
    for (int dst = 0; dst < 4; ++dst) {
      if (src != dst) pool_[dst] = Mix(pool_[dst], HashMix(pool_[src], hash_const));
    }
  }
  // At most two entropy words, so none lies beyond the pool's four.
}

std::array<uint64_t, 4> SeedSequence::GenerateState64x4() const {
  std::array<uint32_t, 8> w{};
  uint32_t hash_const = kInitB;
  for (int k = 0; k < 8; ++k) {
    uint32_t d = pool_[k % 4];
    d ^= hash_const;
    hash_const *= kMultB;
    d *= hash_const;
    d ^= d >> kXShift;
    w[k] = d;
  }
  std::array<uint64_t, 4> out{};
  for (int j = 0; j < 4; ++j) out[j] = w[2 * j] | (static_cast<uint64_t>(w[2 * j + 1]) << 32);
  return out;
}

Pcg64::Pcg64(const SeedSequence& seq) {
  const auto v = seq.GenerateState64x4();
  const uint128 init_state = (static_cast<uint128>(v[0]) << 64) | v[1];
  const uint128 init_seq = (static_cast<uint128>(v[2]) << 64) | v[3];
  s_.state = 0;
  s_.inc = (init_seq << 1) | 1u;
  Advance();
  s_.state += init_state;
  Advance();
}

void Pcg64::Advance() { s_.state = s_.state * kPcgMultiplier + s_.inc; }

uint64_t Pcg64::Next64() {
  Advance();
  const auto hi = static_cast<uint64_t>(s_.state >> 64);
  const auto lo = static_cast<uint64_t>(s_.state);
  return RotateRight(hi ^ lo, static_cast<unsigned>(s_.state >> 122));
}

uint32_t Pcg64::Next32() {
  if (s_.has_uint32) {
    s_.has_uint32 = false;
    return s_.uinteger;
  }
  const uint64_t v = Next64();
  s_.has_uint32 = true;
  s_.uinteger = static_cast<uint32_t>(v >> 32);
  return static_cast<uint32_t>(v & 0xffffffffu);
}

double Pcg64::NextDouble() {
  return static_cast<double>(Next64() >> 11) * (1.0 / 9007199254740992.0);
}

double Generator::Uniform(double low, double high) {
  return low + (high - low) * bits_.NextDouble();
}

double Generator::Random() { return bits_.NextDouble(); }

int64_t Generator::Integers(int64_t low, int64_t high) {
  assert(low < high && high - low <= 0xffffffffll);
  const auto rng = static_cast<uint32_t>(high - 1 - low);
  if (rng == 0) return low;
  // Lemire's bounded method on 32-bit draws (numpy buffered_bounded_lemire_uint32).
  const uint64_t excl = static_cast<uint64_t>(rng) + 1;
  uint64_t m = static_cast<uint64_t>(bits_.Next32()) * excl;
  auto left = static_cast<uint32_t>(m);
  if (left < excl) {
    const auto threshold = static_cast<uint32_t>((0xffffffffu - rng) % excl);
    while (left < threshold) {
      m = static_cast<uint64_t>(bits_.Next32()) * excl;
      left = static_cast<uint32_t>(m);
    }
  }
  return low + static_cast<int64_t>(m >> 32);
}

}  // namespace strider::env
