// Fixed pseudo-random floats for the network tests that pin exact results:
// `n` standard normals of common::NoiseSource(seed), times `scale`.
#pragma once

#include <cstdint>
#include <vector>

#include "common/noise.h"

namespace strider::testing {

inline std::vector<float> RandomVector(uint64_t seed, size_t n, float scale) {
  std::vector<float> v(n);
  common::NoiseSource(seed).Fill(0, 0, v.data(), n);
  for (float& f : v) f *= scale;
  return v;
}

}  // namespace strider::testing
