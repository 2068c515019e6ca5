// numpy's default generator, bit for bit: SeedSequence -> PCG64 -> Generator,
// exactly as `gymnasium.utils.seeding.np_random(seed)` builds it (numpy 1.24,
// SEMANTICS.md section 12). With it, seed s gives the reference's terrain s.
//
// Not thread-safe; one Generator per thread. Plain value types, cheap to copy.
#pragma once

#include <array>
#include <cstdint>

namespace strider::env {

__extension__ typedef unsigned __int128 uint128;

// numpy.random.SeedSequence(seed) with no spawn key and pool size 4.
class SeedSequence {
 public:
  explicit SeedSequence(uint64_t seed);
  const std::array<uint32_t, 4>& pool() const { return pool_; }
  // generate_state(4, uint64): the words PCG64 is seeded with.
  std::array<uint64_t, 4> GenerateState64x4() const;

 private:
  std::array<uint32_t, 4> pool_{};
};

// The full PCG64 bit-generator state, as numpy's `PCG64.state` reports it.
struct Pcg64State {
  uint128 state = 0;
  uint128 inc = 0;
  bool has_uint32 = false;  // a cached high half of a 64-bit draw is pending
  uint32_t uinteger = 0;    // that cached half
  bool operator==(const Pcg64State&) const = default;
};

class Pcg64 {
 public:
  explicit Pcg64(const SeedSequence& seq);
  uint64_t Next64();
  // Low half of a 64-bit draw first; the high half is cached for the next call.
  uint32_t Next32();
  // (Next64() >> 11) * 2^-53; ignores the 32-bit cache.
  double NextDouble();
  const Pcg64State& state() const { return s_; }
  // Continues from another generator's state (numpy's bit_generator.state
  // set by hand: the Python env's np_random). inc must be odd, as PCG64's.
  void set_state(const Pcg64State& s) { s_ = s; }

 private:
  void Advance();
  Pcg64State s_;
};

// numpy.random.Generator methods the environment uses (scalar arguments).
class Generator {
 public:
  explicit Generator(uint64_t seed) : bits_(SeedSequence(seed)) {}
  // low + (high - low) * next_double().
  double Uniform(double low, double high);
  // next_double() in [0, 1).
  double Random();
  // integers(low, high) with endpoint=False, int64; draws nothing when
  // high - low == 1. Requires low < high and high - low < 2^32.
  int64_t Integers(int64_t low, int64_t high);
  const Pcg64State& state() const { return bits_.state(); }
  Pcg64& bits() { return bits_; }

 private:
  Pcg64 bits_;
};

}  // namespace strider::env
