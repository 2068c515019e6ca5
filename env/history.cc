#include "env/history.h"

#include <algorithm>
#include <cassert>

namespace strider::env {

ObservationHistory::ObservationHistory(int k) : k_(k), stacked_(static_cast<size_t>(k) * kObsSize) {
  assert(k >= 1);
}

void ObservationHistory::Reset(const Observation& first) {
  std::fill(stacked_.begin(), stacked_.end(), 0.0f);
  Push(first);
}

void ObservationHistory::Push(const Observation& obs) {
  std::copy(stacked_.begin() + kObsSize, stacked_.end(), stacked_.begin());
  std::copy(obs.begin(), obs.end(), stacked_.end() - kObsSize);
}

}  // namespace strider::env
