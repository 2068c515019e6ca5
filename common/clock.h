// Milliseconds on the steady clock, for heartbeats, leases and timeouts.
#pragma once

#include <chrono>
#include <cstdint>

namespace strider::common {

inline int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace strider::common
