#include "worker/server_link.h"

#include <unistd.h>

#include <algorithm>

#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "proto/security.h"

namespace strider::worker {

using common::NowMs;

std::string DefaultWorkerName() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  return std::string(host) + ":" + std::to_string(getpid());
}

ServerLink::ServerLink(ConnectionOptions options, std::string server, std::function<void()> hello)
    : o_(std::move(options)),
      server_(std::move(server)),
      hello_(std::move(hello)),
      health_(o_.health_file) {
  last_contact_ms_ = NowMs();
  if (o_.metrics) {
    std::vector<std::string> kinds;
    for (int k = 0; k < proto::kRejectKinds; ++k) {
      kinds.emplace_back(proto::RejectName(proto::RejectAt(k)));
    }
    const metrics::WireCounters c = metrics::WireCounters::Register(o_.metrics->registry(), kinds);
    wire_metrics_ = c;
    rejects_.Observe([c](proto::Reject r) {
      c.rejected[static_cast<size_t>(proto::RejectIndex(r))]->Increment();
    });
    worker_metrics_ = metrics::WorkerCounters::Register(o_.metrics->registry());
  }
}

void ServerLink::Connect() {
  socket_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::dealer);
  proto::ConfigureSocket(*socket_, limits_);
  if (o_.curve) proto::ApplyCurveClient(*socket_, *o_.curve);
  socket_->connect(o_.connect);  // a new socket resolves the host name again
  last_heard_ms_ = NowMs();
  hello_();
}

void ServerLink::Send(wire::Kind kind, const google::protobuf::MessageLite& body) {
  const size_t n = proto::Send(*socket_, nullptr, proto::MakeHeader(kind, run_id_, ++seq_), body);
  if (wire_metrics_) wire_metrics_->bytes_out->Increment(static_cast<double>(n));
  last_sent_ms_ = NowMs();
}

void ServerLink::SayBye() {
  Send(wire::BYE, wire::Bye{});
  socket_->set(zmq::sockopt::linger, proto::kByeLingerMs);
}

void ServerLink::Welcomed(const std::string& run_id) {
  run_id_ = run_id;
  backoff_ms_ = 100;
}

bool ServerLink::Drain(int timeout_ms, const std::function<bool(proto::RawMessage&)>& handle) {
  zmq::pollitem_t item{socket_->handle(), 0, ZMQ_POLLIN, 0};
  proto::PollIn(item, timeout_ms);
  for (;;) {
    proto::RawMessage m;
    const auto st = proto::Receive(*socket_, false, &m, /*split_body=*/true);
    if (st == proto::RecvStatus::kNone) return true;
    if (wire_metrics_) wire_metrics_->bytes_in->Increment(static_cast<double>(m.bytes));
    if (st == proto::RecvStatus::kBadFrames) {
      rejects_.Add(proto::Reject::kTruncated);
      continue;
    }
    if (!handle(m)) return false;
  }
}

std::optional<wire::Header> ServerLink::Triage(const proto::RawMessage& m) {
  wire::Header h;
  if (!ReadHeader(m, &h)) return std::nullopt;
  if (h.kind() == wire::HEARTBEAT) return std::nullopt;
  if (h.kind() == wire::REJECT) {
    OnReject(m.body);
    return std::nullopt;
  }
  return h;
}

bool ServerLink::ReadHeader(const proto::RawMessage& m, wire::Header* h) {
  if (Status rej = proto::DecodeHeader(m.header, limits_, "", h); !rej.ok()) {
    rejects_.Add(proto::RejectOf(rej));
    if (proto::RejectOf(rej) == proto::Reject::kWrongVersion) {
      spdlog::error("the {} speaks another protocol: {}", server_, rej.message());
      refusal_ =
          Status::InvalidArgument("the " + server_ + " speaks another protocol (" + rej.message() +
                                  "): run the same strider version on both sides");
      return false;
    }
    spdlog::warn("dropped a message from the {}: {}", server_, rej.message());
    return false;
  }
  last_heard_ms_ = last_contact_ms_ = NowMs();
  reconnect_at_ms_ = 0;
  return true;
}

void ServerLink::OnReject(const std::string& body) {
  wire::Reject r;
  (void)proto::DecodeBody(body, limits_, &r);
  if (r.fatal()) {
    spdlog::error("the {} refuses this worker: {}", server_, r.reason());
    refusal_ = Status::InvalidArgument("the " + server_ + " refuses this worker: " + r.reason());
    return;
  }
  spdlog::warn("{} refused a message ({}); registering again", server_, r.reason());
  hello_();
}

void ServerLink::DropUnusable(const std::string& what, const Status& why) {
  rejects_.Add(proto::Reject::kInvalid);
  spdlog::warn("dropped {}: {}", what, why.message());
}

Status ServerLink::GaveUp() const {
  return Status::Error(StatusCode::kUnavailable, "no " + server_ + " at " + o_.connect + " for " +
                                                     std::to_string(o_.give_up_after_ms) +
                                                     " ms (--give-up-after-ms): gave up");
}

std::string ServerLink::CurveHint() const {
  if (!o_.curve || !run_id_.empty()) return "";
  return " (CURVE: if the " + server_ +
         " runs, check that --curve-server-key is its .pub and that this worker's .pub is in "
         "its --curve-allow)";
}

bool ServerLink::Tick(int64_t hb) {
  health_.Beat();
  const int64_t now = NowMs();
  // The loop calls this every few milliseconds; a much longer gap is time the
  // process did not run (SIGSTOP, a suspended laptop): the server cannot have
  // been heard then, so that time is not its silence. At least 2 s, so that a
  // busy machine's scheduling delays under a short test heartbeat do not count.
  if (last_tick_ms_ != 0 && now - last_tick_ms_ > std::max<int64_t>(3 * hb, 2000)) {
    const int64_t gap = now - last_tick_ms_ - hb;
    spdlog::warn(
        "this process did not run for {} ms (stopped, suspended or blocked): that time does not "
        "count as the {}'s silence",
        now - last_tick_ms_, server_);
    last_heard_ms_ = std::min(now, last_heard_ms_ + gap);
    last_contact_ms_ = std::min(now, last_contact_ms_ + gap);
    if (reconnect_at_ms_ != 0) reconnect_at_ms_ = std::min(now, reconnect_at_ms_ + gap);
  }
  last_tick_ms_ = now;
  if (now - last_sent_ms_ >= hb) Send(wire::HEARTBEAT, wire::Heartbeat{});
  if (reconnect_at_ms_ == 0 && now - last_heard_ms_ > 3 * hb) {
    if (o_.give_up_after_ms > 0 && now - last_contact_ms_ > o_.give_up_after_ms) {
      spdlog::error("no {} at {} for {} ms: giving up{}", server_, o_.connect,
                    now - last_contact_ms_, CurveHint());
      return false;
    }
    // Half to all of the back-off, so that workers that lost the same server
    // do not all come back in the same millisecond.
    const int64_t delay =
        backoff_ms_ / 2 + static_cast<int64_t>(rng_() % static_cast<uint32_t>(backoff_ms_ / 2 + 1));
    spdlog::warn("{} at {} silent for {} ms: reconnecting in {} ms{}", server_, o_.connect,
                 now - last_heard_ms_, delay, CurveHint());
    reconnect_at_ms_ = now + delay;
  }
  if (reconnect_at_ms_ != 0 && now >= reconnect_at_ms_) {
    reconnect_at_ms_ = 0;
    backoff_ms_ = std::min(backoff_ms_ * 2, o_.max_backoff_ms);
    Connect();
  }
  return true;
}

}  // namespace strider::worker
