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

// Why a message was dropped, counted per kind in the metrics: the wire's
// codes of Status, StatusCode::kGarbage ... kFull (base/status.h).
using Reject = StatusCode;
inline constexpr int kRejectKinds =
    static_cast<int>(StatusCode::kFull) - static_cast<int>(StatusCode::kGarbage) + 1;
// A kind's index in 0 .. kRejectKinds - 1, and back.
inline int RejectIndex(Reject r) {
  return static_cast<int>(r) - static_cast<int>(StatusCode::kGarbage);
}
inline Reject RejectAt(int k) {
  return static_cast<Reject>(static_cast<int>(StatusCode::kGarbage) + k);
}
// "garbage", "wrong_run", ...: how metrics and logs name a kind.
const char* RejectName(Reject r);

// The kind of a refusal (a Status of a wire code); kInvalid for any other error.
inline Reject RejectOf(const Status& s) {
  const int k = RejectIndex(s.code());
  return k >= 0 && k < kRejectKinds ? s.code() : Reject::kInvalid;
}
inline Status Rejected(Reject r, std::string message) {
  return Status::Error(r, std::move(message));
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
