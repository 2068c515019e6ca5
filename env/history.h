// Observation history: the last k observations stacked, oldest first, newest
// last, zero-padded after a reset (k = 1 is the plain observation). This is the
// short-term memory that feed-forward policies use to infer velocities and
// gait phase. Holds a fixed buffer; Push() does not allocate.
#pragma once

#include <vector>

#include "env/observation.h"

namespace strider::env {

class ObservationHistory {
 public:
  explicit ObservationHistory(int k);
  int k() const { return k_; }
  int size() const { return k_ * kObsSize; }  // floats in stacked()
  // Starts an episode: clears the history and pushes the reset observation.
  void Reset(const Observation& first);
  void Push(const Observation& obs);
  // k * 24 floats: slot 0 is the oldest, slot k-1 the newest.
  const std::vector<float>& stacked() const { return stacked_; }

 private:
  int k_;
  std::vector<float> stacked_;
};

}  // namespace strider::env
