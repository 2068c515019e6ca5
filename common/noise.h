// Counter-based Gaussian noise for Evolution Strategies: the perturbation of
// pair `index` in `generation` is a pure function of (run_seed, generation,
// index), so a worker regenerates any perturbation from three integers instead
// of receiving it, no noise table is stored, and results never depend on which
// worker drew what or in which order.
//
// Generator: Random123's Philox4x32-10 (the Debian package librandom123-dev),
// key = run_seed (two 32-bit words, low first), counter words
//   c0 = block number (main draws) or sample number (fallback draws)
//   c1 = index, c2 = generation (each < 2^32, asserted)
//   c3 = 0 for the main draws, 1, 2, ... for a sample's fallback attempts
// Philox is a bijection of the counter for each key, so no two of these
// share bits.
//
// Normals come from Marsaglia and Tsang's 128-layer ziggurat: sample k takes
// word k%3 of main block k/3 as its signed value and 7 bits of the block's
// word 3 as its layer (bits independent of the value, which avoids the
// original's correlation between them); the ~1.2% of samples that fall outside the
// fast path draw fresh words from their own fallback blocks. The tables and
// the rare log/exp calls use DetExp/DetLog, so no libm result enters. About
// 5x faster than Box-Muller here, which is what lets the coordinator rebuild
// a generation's noise within its time budget. Every sample is a pure
// function of (run_seed, generation, index, k), so any range of a vector can
// be generated alone (FillRange), and Fill(n) is a prefix of Fill(m > n).
//
// The bits are fixed forever: tests/common/noise_test.cc pins a hash of them.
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
  static constexpr uint64_t kMaxCounter = uint64_t{1} << 32;

  explicit NoiseSource(uint64_t run_seed) : seed_(run_seed) {}

  // Writes n standard normal floats for (generation, index) to out[0..n).
  // Requires generation, index < kMaxCounter and n <= 2^32.
  void Fill(uint64_t generation, uint64_t index, float* out, size_t n) const {
    FillRange(generation, index, 0, out, n);
  }
  // Samples [begin, begin + n) of the same vector, to out[0..n).
  void FillRange(uint64_t generation, uint64_t index, size_t begin, float* out, size_t n) const;

  uint64_t run_seed() const { return seed_; }

 private:
  uint64_t seed_;
};

}  // namespace strider::common
