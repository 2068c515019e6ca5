// A 64-bit FNV-1a hash of a trajectory's bits (observations, rewards, flags),
// for determinism checks: equal hashes mean bit-identical episodes.
#pragma once

#include <cstdint>
#include <cstring>

#include "env/walker.h"

namespace strider::env {

class TrajectoryHash {
 public:
  void Add(const StepResult& r) {
    AddBytes(r.obs.data(), sizeof(float) * r.obs.size());
    AddBytes(&r.reward, sizeof r.reward);
    const unsigned char flags =
        static_cast<unsigned char>((r.terminated ? 1 : 0) | (r.truncated ? 2 : 0));
    AddBytes(&flags, 1);
  }
  void Add(const Observation& obs) { AddBytes(obs.data(), sizeof(float) * obs.size()); }
  uint64_t value() const { return h_; }

 private:
  void AddBytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) {
      h_ ^= b[k];
      h_ *= 0x100000001b3ull;
    }
  }
  uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace strider::env
