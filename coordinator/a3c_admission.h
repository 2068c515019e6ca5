// Which of an A3C learner's pulls and pushes the parameter server answers,
// and when, so that no learner can make it send a flood of parameters:
//  - a learner pulls once per registration, and again only if the parameters
//    it was sent did not decode; a pull while it holds parameters sent less
//    than a heartbeat ago, or beyond its rate, is answered later (Due), once;
//  - a push is taken only as the answer to the parameters last sent to the
//    learner (one push in flight, computed on them), and within its rate; a
//    push beyond the rate is answered once the rate allows (Due);
//  - the rate: a token bucket of PushRate a second, which no honest learner
//    gets near, for its pushes and pulls together.
// One per learner. Pure logic: time is passed in. Not thread-safe.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>

#include "base/status.h"
#include "config/a3c_config.h"
#include "coordinator/token_bucket.h"

namespace strider::coordinator {

// Env steps a second that no learner thread can exceed (one walker steps at
// about 26,000 a second on this project's machines): what bounds a learner's
// pushes a second (PushRate).
inline constexpr double kMaxLearnerStepsPerSecond = 200000;

// Pushes a second a learner may make: no honest one gets near it.
inline double PushRate(const config::A3cConfig& c) {
  return kMaxLearnerStepsPerSecond / (static_cast<double>(c.envs_per_learner) * c.n_steps);
}

class PushAdmission {
 public:
  // `per_second` pushes and pulls a second (bursts of up to 4, or more at a
  // higher rate); parameters are fresh for `heartbeat_ms` after they are sent.
  PushAdmission(double per_second, int64_t heartbeat_ms)
      : per_second_(per_second),
        heartbeat_ms_(heartbeat_ms),
        rate_(per_second, std::max(4.0, per_second)) {}

  // It registered (again): it pulls first; nothing held back is answered.
  void Registered() {
    sent_version_.reset();
    deferred_answer_.reset();
  }
  // Parameters of `version` were sent to it at now_ms.
  void Sent(uint64_t version, int64_t now_ms) {
    sent_version_ = version;
    params_sent_ms_ = now_ms;
  }

  // A pull at now_ms: true: answer it now; false: it is answered later (Due).
  bool Pull(int64_t now_ms);

  // A push of `seq` computed on `version`, at now_ms, that passed the
  // parameter server's rules: OK to take it, or why not, the code the reject
  // kind: kInFlight (before the answer to its previous push or pull),
  // kRateLimited (beyond its rate: answered later, Due), kInvalid (computed
  // on other parameters than those sent: `*answer` is set, to answer it with
  // the current ones). But for kInFlight, the parameters sent count as answered.
  Status Push(uint64_t seq, uint64_t version, int64_t now_ms, bool* answer);
  // A refused push at now_ms: whether to answer it with the current
  // parameters (it may have them: none fresher sent since, and its rate
  // allows), so that an honest learner goes on and a flood of pushes gets no
  // flood of answers.
  bool AnswerRefused(int64_t now_ms) { return sent_version_ && rate_.Take(now_ms); }
  // An answer held back that is due at now_ms, as the rate allows: the
  // push's sequence number (0 for a pull); none if there is none.
  std::optional<uint64_t> Due(int64_t now_ms);

 private:
  double per_second_;
  int64_t heartbeat_ms_;
  // The version of the parameters last sent, until it pushes: a push is
  // taken only as the answer to them (one in flight, computed on them).
  std::optional<uint64_t> sent_version_;
  int64_t params_sent_ms_ = 0;
  // An answer held back (the push's sequence number, 0 for a pull), due from
  // deferred_until_ms_ on, as the rate allows.
  std::optional<uint64_t> deferred_answer_;
  int64_t deferred_until_ms_ = 0;
  TokenBucket rate_;  // its pushes and pulls
};

}  // namespace strider::coordinator
