#include "coordinator/a3c_admission.h"
#include "proto/codec.h"

#include <string>

namespace strider::coordinator {

bool PushAdmission::Pull(int64_t now_ms) {
  if (deferred_answer_ || (sent_version_ && now_ms - params_sent_ms_ < heartbeat_ms_) ||
      !rate_.Take(now_ms)) {
    if (!deferred_answer_) {
      deferred_answer_ = 0;
      deferred_until_ms_ = sent_version_ ? params_sent_ms_ + heartbeat_ms_ : now_ms;
    }
    return false;
  }
  return true;
}

Status PushAdmission::Push(uint64_t seq, uint64_t version, int64_t now_ms, bool* answer) {
  *answer = false;
  if (!sent_version_) {  // the answer to its previous push (or pull) is on its way
    return proto::Rejected(proto::Reject::kInFlight, "before the answer to its previous push");
  }
  const uint64_t sent = *sent_version_;
  sent_version_.reset();
  if (!rate_.Take(now_ms)) {
    deferred_answer_ = seq;
    deferred_until_ms_ = now_ms;
    return proto::Rejected(
        proto::Reject::kRateLimited,
        "beyond " + std::to_string(per_second_) + " a second, the most an honest learner makes");
  }
  if (version != sent) {
    *answer = true;
    return proto::Rejected(proto::Reject::kInvalid,
                           "computed on version " + std::to_string(version) +
                               ", but it was sent version " + std::to_string(sent));
  }
  return Status::Ok();
}

std::optional<uint64_t> PushAdmission::Due(int64_t now_ms) {
  if (!deferred_answer_ || now_ms < deferred_until_ms_ || !rate_.Take(now_ms)) return {};
  const uint64_t seq = *deferred_answer_;
  deferred_answer_.reset();
  return seq;
}

}  // namespace strider::coordinator
