#include "proto/codec.h"

#include "base/enum_names.h"

namespace strider::proto {

const char* RejectName(Reject r) {
  static constexpr EnumName<Reject> kNames[] = {
      {Reject::kGarbage, "garbage"},     {Reject::kTruncated, "truncated"},
      {Reject::kOversized, "oversized"}, {Reject::kWrongVersion, "wrong_version"},
      {Reject::kWrongRun, "wrong_run"},  {Reject::kUnexpected, "unexpected"},
      {Reject::kInvalid, "invalid"},     {Reject::kDuplicate, "duplicate"},
      {Reject::kStale, "stale"},         {Reject::kNotLeased, "not_leased"},
      {Reject::kInFlight, "in_flight"},  {Reject::kRateLimited, "rate_limited"},
      {Reject::kFull, "full"},
  };
  return NameOf(kNames, r);
}

uint64_t RejectCounters::total() const {
  uint64_t t = 0;
  for (uint64_t v : n_) t += v;
  return t;
}

std::string RejectCounters::Summary() const {
  std::string s;
  for (int k = 0; k < kRejectKinds; ++k) {
    if (n_[k] == 0) continue;
    if (!s.empty()) s += ' ';
    s += RejectName(RejectAt(k));
    s += '=';
    s += std::to_string(n_[k]);
  }
  return s.empty() ? "none" : s;
}

Status DecodeHeader(std::string_view bytes, const WireLimits& limits, const std::string& run_id,
                    wire::Header* out) {
  if (bytes.size() > limits.max_header_bytes) {
    return Rejected(Reject::kOversized, "header frame of " + std::to_string(bytes.size()) +
                                            " bytes exceeds " +
                                            std::to_string(limits.max_header_bytes));
  }
  if (!out->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Rejected(Reject::kGarbage, "header frame does not parse");
  }
  if (out->protocol_version() != kProtocolVersion) {
    return Rejected(Reject::kWrongVersion,
                    "protocol version " + std::to_string(out->protocol_version()) +
                        ", this build speaks " + std::to_string(kProtocolVersion) +
                        "; run the same strider version on every machine");
  }
  if (!wire::Kind_IsValid(out->kind()) || out->kind() == wire::KIND_UNSPECIFIED) {
    return Rejected(Reject::kGarbage, "unknown message kind " + std::to_string(out->kind()));
  }
  const bool hello = out->kind() == wire::HELLO;  // a worker learns the run id from WELCOME
  if (!run_id.empty() && !hello && out->run_id() != run_id) {
    return Rejected(Reject::kWrongRun,
                    "run id '" + out->run_id().substr(0, 64) + "' is not this run's");
  }
  return Status::Ok();
}

Status DecodeBody(std::string_view bytes, const WireLimits& limits,
                  google::protobuf::MessageLite* out) {
  if (bytes.size() > limits.max_body_bytes) {
    return Rejected(Reject::kOversized, "body frame of " + std::to_string(bytes.size()) +
                                            " bytes exceeds " +
                                            std::to_string(limits.max_body_bytes));
  }
  if (!out->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Rejected(Reject::kGarbage, std::string("body does not parse as ") + out->GetTypeName());
  }
  return Status::Ok();
}

}  // namespace strider::proto
