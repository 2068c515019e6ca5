// A token bucket: at most `per_second` events a second on average, with
// bursts of up to `burst`. The A3C server keeps one per learner, so that no
// learner can push (or pull) faster than an honest one could. Pure logic:
// time is passed in. Not thread-safe.
#pragma once

#include <algorithm>
#include <cstdint>

namespace strider::coordinator {

class TokenBucket {
 public:
  TokenBucket(double per_second, double burst) : rate_(per_second), burst_(burst), tokens_(burst) {}

  // Takes one token at `now_ms` if there is one.
  bool Take(int64_t now_ms) {
    if (last_ms_ >= 0 && now_ms > last_ms_) {
      tokens_ = std::min(burst_, tokens_ + rate_ * static_cast<double>(now_ms - last_ms_) / 1e3);
    }
    last_ms_ = std::max(last_ms_, now_ms);
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_, burst_, tokens_;
  int64_t last_ms_ = -1;
};

}  // namespace strider::coordinator
