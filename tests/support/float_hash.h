// FNV-1a over the bits of floats, for tests that pin exact results.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace strider::testing {

inline uint64_t Fnv1a(const float* v, size_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t k = 0; k < n; ++k) {
    uint32_t bits = 0;
    std::memcpy(&bits, &v[k], 4);
    for (int b = 0; b < 4; ++b) {
      h ^= (bits >> (8 * b)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}
inline uint64_t Fnv1a(const std::vector<float>& v) { return Fnv1a(v.data(), v.size()); }

}  // namespace strider::testing
