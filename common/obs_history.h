// Observation history: the last k transformed observations (normalised by
// default; common/obs_transform.h) stacked, oldest first, newest last,
// zero-padded after a reset (k = 1 is the plain observation). This is the
// short-term memory that feed-forward policies use to infer velocities and
// gait phase; the policy runner (common/policy_runner.h) feeds it. Holds a
// fixed buffer; Push() does not allocate. Lives in common/ beside the runner
// (not in env/) because it is the policy's input stage: common/ does not
// depend on env/.
#pragma once

#include <vector>

#include "common/policy_spec.h"

namespace strider::common {

class ObservationHistory {
 public:
  explicit ObservationHistory(int k);
  int k() const { return k_; }
  int size() const { return k_ * kPolicyObsSize; }  // floats in stacked()
  // Starts an episode: clears the history and pushes the reset observation.
  // Observations are kPolicyObsSize floats.
  void Reset(const float* first);
  void Push(const float* obs);
  // k * 24 floats: slot 0 is the oldest, slot k-1 the newest.
  const std::vector<float>& stacked() const { return stacked_; }

 private:
  int k_;
  std::vector<float> stacked_;
};

}  // namespace strider::common
