// Decoding of untrusted bytes from the wire: every decode is bounded and
// validated, and a failure names what was wrong and which kind of rejection it
// is, for the receiver to log, count and drop. Nothing here aborts.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/size_limits.h"
#include "proto/wire.pb.h"

namespace strider::proto {

// 2: the run configs carry the policy kind (MLP or LSTM), the history and the
// terrain curriculum; a version-1 peer would ignore them and run other
// episodes than the coordinator's, so it is refused as wrong_version.
inline constexpr uint32_t kProtocolVersion = 2;

// Size limits, per frame (common/size_limits.h). The socket-level cap
// (ZMQ_MAXMSGSIZE) is the sum.
struct WireLimits {
  size_t max_header_bytes = common::kMaxHeaderBytes;
  size_t max_body_bytes = common::kMaxBodyBytes;  // a generation's parameters dominate
};

// Why a message was dropped; counted per kind in the metrics.
enum class Reject : int {
  kGarbage = 0,   // does not parse as the declared message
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
  kCount
};
const char* RejectName(Reject r);

struct Rejection {
  Reject kind = Reject::kGarbage;
  std::string message;
};

class RejectCounters {
 public:
  void Add(Reject r) { ++n_[static_cast<int>(r)]; }
  uint64_t count(Reject r) const { return n_[static_cast<int>(r)]; }
  uint64_t total() const;
  // "garbage=1 stale=3 ..." for the non-zero kinds; "none" if all are zero.
  std::string Summary() const;

 private:
  std::array<uint64_t, static_cast<int>(Reject::kCount)> n_{};
};

// Parses a header frame and checks its version, kind, and run id (`run_id`
// empty accepts any; HELLO is exempt, since the worker learns it in WELCOME).
std::optional<Rejection> DecodeHeader(std::string_view bytes, const WireLimits& limits,
                                      const std::string& run_id, wire::Header* out);

// Parses a body frame of the given message type within the limits.
std::optional<Rejection> DecodeBody(std::string_view bytes, const WireLimits& limits,
                                    google::protobuf::MessageLite* out);

}  // namespace strider::proto
