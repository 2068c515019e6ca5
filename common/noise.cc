#include "common/noise.h"

#include <array>
#include <cassert>
#include <cmath>

#include <Random123/philox.h>

#include "common/detmath.h"
#include "common/philox_lanes.h"

namespace strider::common {
namespace {

using Philox = r123::Philox4x32;

// Marsaglia & Tsang's ziggurat for the standard normal, 128 layers (J. Stat.
// Softw. 5(8), 2000), with the tables computed once from DetExp/DetLog so
// they are the same bits everywhere.
struct Ziggurat {
  static constexpr double kR = 3.442619855899;  // start of the tail
  std::array<uint32_t, 128> k{};                // fast-path bounds on |hz|
  std::array<double, 128> w{};                  // layer widths / 2^31
  std::array<double, 128> f{};                  // density at each layer's edge

  Ziggurat() {
    const double m1 = 2147483648.0;
    const double vn = 9.91256303526217e-3;
    double dn = kR, tn = dn;
    const double q = vn / DetExp(-0.5 * dn * dn);
    k[0] = static_cast<uint32_t>((dn / q) * m1);
    k[1] = 0;
    w[0] = q / m1;
    w[127] = dn / m1;
    f[0] = 1.0;
    f[127] = DetExp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * DetLog(vn / dn + DetExp(-0.5 * dn * dn)));
      k[i + 1] = static_cast<uint32_t>((dn / tn) * m1);
      tn = dn;
      f[i] = DetExp(-0.5 * dn * dn);
      w[i] = dn / m1;
    }
  }
};

const Ziggurat& Tables() {
  static const Ziggurat z;
  return z;
}

// A uniform in (0, 1) from 32 bits.
double Uniform(uint32_t bits) { return (static_cast<double>(bits) + 0.5) * (1.0 / 4294967296.0); }

Philox::ctr_type Counter(uint32_t c0, uint64_t index, uint64_t generation, uint32_t domain) {
  return {{c0, static_cast<uint32_t>(index), static_cast<uint32_t>(generation), domain}};
}

// Sample `k` from its two main words (hz: value bits, layer: the layer's
// bits, independent of hz). Rejections, about 1.2% of samples, draw from
// sample k's own fallback blocks, so every sample stays a pure function of
// (seed, generation, index, k).
double Sample(const Ziggurat& z, const Philox& philox, const Philox::key_type& key,
              uint64_t generation, uint64_t index, uint32_t k, uint32_t hz_bits,
              uint32_t layer_bits) {
  for (uint32_t attempt = 1;; ++attempt) {
    const auto hz = static_cast<int32_t>(hz_bits);
    const uint32_t iz = layer_bits & 127u;
    const auto habs = static_cast<uint32_t>(hz < 0 ? -static_cast<int64_t>(hz) : hz);
    if (habs < z.k[iz]) return hz * z.w[iz];
    const auto g = philox(Counter(k, index, generation, attempt), key);
    if (iz == 0) {  // the tail beyond kR
      const double x = -DetLog(Uniform(g[0])) / Ziggurat::kR;
      const double y = -DetLog(Uniform(g[1]));
      if (y + y >= x * x) return hz > 0 ? Ziggurat::kR + x : -Ziggurat::kR - x;
    } else {  // the wedge of layer iz
      const double x = hz * z.w[iz];
      if (z.f[iz] + Uniform(g[0]) * (z.f[iz - 1] - z.f[iz]) < DetExp(-0.5 * x * x)) return x;
    }
    hz_bits = g[2];
    layer_bits = g[3];
  }
}

}  // namespace

void NoiseSource::FillRange(uint64_t generation, uint64_t index, size_t begin, float* out,
                            size_t n) const {
  assert(generation < kMaxCounter && index < kMaxCounter);
  assert(begin + n <= (size_t{1} << 32));
  const Philox philox;
  const Philox::key_type key = {{static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32)}};
  const Ziggurat& z = Tables();
  // Sample k from its block's words: the fast path inline; Sample() repeats
  // it and handles the rest. Block b holds samples 3b, 3b+1, 3b+2: values in
  // words 0, 1, 2 and their layers in bits 0-6, 8-14, 16-22 of word 3.
  auto one = [&](size_t k, uint32_t value, uint32_t layers) {
    const size_t s = k % 3;
    const auto hz = static_cast<int32_t>(value);
    const uint32_t iz = (layers >> (8 * s)) & 127u;
    const auto habs = static_cast<uint32_t>(hz < 0 ? -static_cast<int64_t>(hz) : hz);
    const double v = habs < z.k[iz] ? hz * z.w[iz]
                                    : Sample(z, philox, key, generation, index,
                                             static_cast<uint32_t>(k), value, iz);
    return static_cast<float>(v);
  };
  size_t k = begin;
  const size_t end = begin + n;
  // Whole runs of kPhiloxLanes blocks at once, the rest block by block.
  while (k < end) {
    const auto b = static_cast<uint32_t>(k / 3);
    if (k % 3 == 0 && end - k >= 3 * kPhiloxLanes) {
      PhiloxLaneWords words;
      Philox4x32Lanes(b, static_cast<uint32_t>(index), static_cast<uint32_t>(generation), 0, key[0],
                      key[1], &words);
      for (int l = 0; l < kPhiloxLanes; ++l) {
        for (size_t s = 0; s < 3; ++s, ++k) *out++ = one(k, words.w[s][l], words.w[3][l]);
      }
      continue;
    }
    const auto words = philox(Counter(b, index, generation, 0), key);
    for (size_t s = k % 3; s < 3 && k < end; ++s, ++k) *out++ = one(k, words[s], words[3]);
  }
}

}  // namespace strider::common
