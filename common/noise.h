// Counter-based Gaussian noise for Evolution Strategies: the perturbation of
// pair `index` in `generation` is a pure function of (run_seed, generation,
// index), so a worker regenerates any perturbation from three integers instead
// of receiving it, no noise table is stored, and results never depend on which
// worker drew what or in which order.
//
// Generator: Random123's Philox4x32-10 (the Debian package librandom123-dev),
// key = run_seed (two 32-bit words, low first), counter words
//   c0 = block number within the vector (0, 1, 2, ...)
//   c1 = index bits 0..31
//   c2 = generation bits 0..31
//   c3 = index bits 32..47 | generation bits 32..47 << 16
// which is injective for generation, index < 2^48 (asserted). Philox is a
// bijection of the counter for each key, so distinct (generation, index,
// block) never share a block of bits.
//
// One block (4 words) gives two normals by Box-Muller: u1 = (k1 + 1) 2^-53 in
// (0, 1] from the 53 high bits of (w1:w0), so log never sees 0; u2 = k2 2^-53
// in [0, 1) from (w3:w2); with R = sqrt(-2 DetLog(u1)), theta = 2 pi u2,
// out[2b] = R DetCos(theta), out[2b+1] = R DetSin(theta), computed in double
// and rounded once to float. Both outputs are used; for odd n the last
// block's sine output is dropped, so Fill(n) is always a prefix of
// Fill(m > n). The largest |value| is sqrt(2 * 53 ln 2) ~ 8.57.
//
// The bits are fixed forever: tests/noise_test.cc pins a hash of them.
//
// Thread-safety: immutable after construction; Fill is const and may be
// called from any number of threads at once.
#pragma once

#include <cstddef>
#include <cstdint>

namespace strider::common {

class NoiseSource {
 public:
  // Largest generation and index (exclusive) the counter layout can encode.
  static constexpr uint64_t kMaxCounter = uint64_t{1} << 48;

  explicit NoiseSource(uint64_t run_seed) : seed_(run_seed) {}

  // Writes n standard normal floats for (generation, index) to out[0..n).
  // Requires generation, index < kMaxCounter and n < 2^33.
  void Fill(uint64_t generation, uint64_t index, float* out, size_t n) const;

  uint64_t run_seed() const { return seed_; }

 private:
  uint64_t seed_;
};

}  // namespace strider::common
