#include "common/obs_history.h"

#include <algorithm>
#include <cassert>

namespace strider::common {

ObservationHistory::ObservationHistory(int k)
    : k_(k), stacked_(static_cast<size_t>(k) * kPolicyObsSize) {
  assert(k >= 1);
}

void ObservationHistory::Reset(const float* first) {
  std::fill(stacked_.begin(), stacked_.end(), 0.0f);
  Push(first);
}

void ObservationHistory::Push(const float* obs) {
  std::copy(stacked_.begin() + kPolicyObsSize, stacked_.end(), stacked_.begin());
  std::copy(obs, obs + kPolicyObsSize, stacked_.end() - kPolicyObsSize);
}

}  // namespace strider::common
