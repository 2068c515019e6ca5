// Decoding of untrusted bytes from the wire: every decode is bounded and
// validated, and a failure names what was wrong and which kind of rejection it
// is, for the receiver to log, count and drop. Nothing here aborts.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "base/status.h"
#include "config/size_limits.h"
#include "proto/wire.pb.h"

namespace strider::proto {

// 2: the run configs carry the policy kind (MLP or LSTM), the history and the
// terrain curriculum; a version-1 peer would ignore them and run other
// episodes than the coordinator's, so it is refused as wrong_version.
// 3: the ES config's mix course (a version-2 worker would run its pairs on
// the main course), and a body may arrive in two frames (transport.h).
inline constexpr uint32_t kProtocolVersion = 3;

// Size limits, per frame (config/size_limits.h). The socket-level cap
// (ZMQ_MAXMSGSIZE) is the sum.
struct WireLimits {
  size_t max_header_bytes = config::kMaxHeaderBytes;
  size_t max_body_bytes = config::kMaxBodyBytes;  // a generation's parameters dominate
};

// Why a message was dropped, counted per kind in the metrics. A refusal is a
// Status of code kRefused whose detail() is one of these (Rejected, RejectOf).
enum class Reject : int {
  kGarbage,       // does not parse as the declared message
  kTruncated,     // wrong number of frames
  kOversized,     // a frame over its limit
  kWrongVersion,  // protocol version mismatch
  kWrongRun,      // run id of another run
  kUnexpected,    // a kind this receiver does not take, or from an unregistered peer
  kInvalid,       // parses, but a field is out of range, NaN, or inconsistent
  kDuplicate,     // a result for a unit that is already complete
  kStale,         // a result for an older generation
  kNotLeased,     // a result for a unit that was never given to its sender
  kInFlight,      // A3C: a push before the answer to the learner's previous one
  kRateLimited,   // A3C: a push or pull beyond the learner's rate limit
  kFull,          // a HELLO beyond the peers the server can hold (--max-peers)
};
inline constexpr int kRejectKinds = static_cast<int>(Reject::kFull) + 1;
// A kind's index in 0 .. kRejectKinds - 1, and back.
inline int RejectIndex(Reject r) { return static_cast<int>(r); }
inline Reject RejectAt(int k) { return static_cast<Reject>(k); }
// "garbage", "wrong_run", ...: how metrics and logs name a kind.
const char* RejectName(Reject r);

// A refusal of kind `r`.
inline Status Rejected(Reject r, std::string message) {
  return Status::Refused(RejectIndex(r), std::move(message));
}
// Whether `s` is a refusal (made by Rejected).
inline bool IsRejection(const Status& s) {
  return s.code() == StatusCode::kRefused && s.detail() >= 0 && s.detail() < kRejectKinds;
}
// The kind of a refusal; kInvalid for any other error.
inline Reject RejectOf(const Status& s) {
  return IsRejection(s) ? RejectAt(s.detail()) : Reject::kInvalid;
}

class RejectCounters {
 public:
  void Add(Reject r) {
    ++n_[RejectIndex(r)];
    if (observer_) observer_(r);
  }
  // Also tells `observer` of each Add (a /metrics counter: metrics/wire_counters.h).
  void Observe(std::function<void(Reject)> observer) { observer_ = std::move(observer); }
  uint64_t count(Reject r) const { return n_[RejectIndex(r)]; }
  uint64_t total() const;
  // "garbage=1 stale=3 ..." for the non-zero kinds; "none" if all are zero.
  std::string Summary() const;

 private:
  std::array<uint64_t, kRejectKinds> n_{};
  std::function<void(Reject)> observer_;
};

// Parses a header frame and checks its version, kind, and run id (`run_id`
// empty accepts any; HELLO is exempt, since the worker learns it in WELCOME).
// A refusal's code is its kind.
Status DecodeHeader(std::string_view bytes, const WireLimits& limits, const std::string& run_id,
                    wire::Header* out);

// Parses a body frame of the given message type within the limits.
Status DecodeBody(std::string_view bytes, const WireLimits& limits,
                  google::protobuf::MessageLite* out);

}  // namespace strider::proto
