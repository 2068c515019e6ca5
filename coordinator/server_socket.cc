#include "coordinator/server_socket.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "proto/descriptor_limit.h"

namespace strider::coordinator {

ServerSocket::ServerSocket(const proto::WireLimits& limits)
    : limits_(limits), socket_(context_, zmq::socket_type::router) {}

Status ServerSocket::Bind(const ServerSocketOptions& o) {
  if (Status s = proto::CheckBindSecurity(o.bind, o.curve.has_value(), o.insecure); !s.ok()) {
    return s;
  }
  peers_ = o.peers;
  // Every TCP peer is a descriptor: the limit decides how many fit.
  const proto::DescriptorLimit limit = proto::RaiseDescriptorLimit();
  if (!limit.error.empty()) {
    spdlog::warn(
        "cannot raise the open-file limit ({}); raise it with `ulimit -n` or the "
        "service's LimitNOFILE",
        limit.error);
  }
  const int room = proto::PeersWithin(limit.soft);
  max_peers_ = o.max_peers > 0 ? std::min(o.max_peers, room) : room;
  if (o.max_peers > room) {
    spdlog::warn("--max-peers {} is more than the open-file limit allows ({} {}s); holding {}",
                 o.max_peers, room, o.peers, max_peers_);
  }
  spdlog::info("open-file limit {}: holds at most {} {}s{}", proto::Describe(limit), max_peers_,
               o.peers, o.max_peers > 0 ? " (--max-peers)" : "");
  Configure(socket_, o.heartbeat_ms);
  if (o.curve) {
    auto zap = proto::SecureServer(context_, socket_, *o.curve);
    if (!zap.ok()) return zap.status().Context("cannot turn CURVE on");
    zap_ = std::move(*zap);
    spdlog::info("CURVE on: {} {} key(s) allowed", o.curve->allowed.size(), o.peers);
  }
  try {
    socket_.bind(o.bind);
  } catch (const zmq::error_t& e) {
    return Status::Unavailable("cannot bind " + o.bind + ": " + e.what() +
                               "; pick a free port with --bind");
  }
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  if (o.relay_bind.empty()) return Status::Ok();
  if (Status s = proto::CheckBindSecurity(o.relay_bind, o.curve.has_value(), o.insecure); !s.ok()) {
    return s.Context("--relay-bind");
  }
  relays_.emplace(context_, zmq::socket_type::router);
  Configure(*relays_, o.heartbeat_ms);
  // One relay's connection queues what a direct socket would queue for each
  // of its workers (ConfigureSocket: 10,000 messages a peer); past its
  // high-water mark a ROUTER drops, so a generation's burst of units for
  // thousands of workers behind one relay needs room for all of them.
  relays_->set(zmq::sockopt::sndhwm, proto::kRelayHwm);
  relays_->set(zmq::sockopt::rcvhwm, proto::kRelayHwm);
  // The context's ZAP handler (above) checks relays' keys against the same list.
  if (o.curve) proto::ApplyCurveServer(*relays_, o.curve->own);
  try {
    relays_->bind(o.relay_bind);
  } catch (const zmq::error_t& e) {
    return Status::Unavailable("cannot bind the relay endpoint " + o.relay_bind + ": " + e.what() +
                               "; pick a free port with --relay-bind");
  }
  relay_endpoint_ = relays_->get(zmq::sockopt::last_endpoint);
  spdlog::info("relays connect to {}", relay_endpoint_);
  return Status::Ok();
}

void ServerSocket::LingerOnClose(int ms) {
  socket_.set(zmq::sockopt::linger, ms);
  if (relays_) relays_->set(zmq::sockopt::linger, ms);
}

void ServerSocket::Configure(zmq::socket_t& socket, int64_t heartbeat_ms) {
  proto::ConfigureSocket(socket, limits_);
  // The kernel closes connections whose peer went silent (a cut link, a
  // SIGKILLed host), so that dead peers do not pile up in the socket: TCP
  // keepalive probes on an idle connection (after three heartbeats, then one
  // a heartbeat, three unanswered: dead), and TCP_USER_TIMEOUT on data left
  // unacknowledged for ten heartbeats (at least 10 s). Not ZMTP pings: each
  // answer cancels a ZeroMQ timer by a scan over every connection's timers,
  // which at ten thousand peers cost more than the coordinator's own work.
  const int beat_s = std::max(1, static_cast<int>(heartbeat_ms / 1000));
  socket.set(zmq::sockopt::tcp_keepalive, 1);
  socket.set(zmq::sockopt::tcp_keepalive_idle, 3 * beat_s);
  socket.set(zmq::sockopt::tcp_keepalive_intvl, beat_s);
  socket.set(zmq::sockopt::tcp_keepalive_cnt, 3);
  socket.set(zmq::sockopt::tcp_maxrt, std::max(10000, static_cast<int>(10 * heartbeat_ms)));
}

size_t ServerSocket::Send(const std::string& identity, wire::Kind kind,
                          const google::protobuf::MessageLite& body, zmq::message_t* shared_tail) {
  const wire::Header header = proto::MakeHeader(kind, run_id_, ++seq_);
  size_t n = 0;
  if (!proto::IsRelayedIdentity(identity)) {
    n = proto::Send(socket_, &identity, header, body, shared_tail);
  } else if (relays_) {
    n = proto::SendRelayed(*relays_, identity, header, body, shared_tail);
  }
  CountOut(n);
  return n;
}

size_t ServerSocket::Forward(std::vector<zmq::message_t>& frames) {
  const size_t n = proto::SendFrames(socket_, frames);
  CountOut(n);
  return n;
}

void ServerSocket::Reject(proto::Reject kind, const std::string& identity, const std::string& why,
                          bool fatal) {
  rejects_.Add(kind);
  // The first few of each kind, then every 1000th: a flood must not flood the log.
  const uint64_t n = ++logged_[proto::RejectIndex(kind)];
  if (n <= 5 || n % 1000 == 0) {
    spdlog::warn("dropped a message ({}, {} so far): {}", proto::RejectName(kind), n, why);
  }
  if (fatal || kind == proto::Reject::kUnexpected || kind == proto::Reject::kWrongRun) {
    wire::Reject r;
    r.set_reason(why);
    r.set_fatal(fatal);
    Send(identity, wire::REJECT, r);
  }
}

void ServerSocket::Refuse(proto::Reject kind, const std::string& identity, const std::string& why) {
  rejects_.Add(kind);
  wire::Reject r;
  r.set_reason(why);
  r.set_fatal(true);
  Send(identity, wire::REJECT, r);
}

bool ServerSocket::DecodeHeader(const proto::RawMessage& m, wire::Header* header) {
  const Status rej = proto::DecodeHeader(m.header, limits_, run_id_, header);
  if (!rej.ok()) Reject(proto::RejectOf(rej), m.identity, rej.message());
  return rej.ok();
}

bool ServerSocket::DecodeBody(const proto::RawMessage& m, google::protobuf::MessageLite* body) {
  const Status rej = proto::DecodeBody(m.body, limits_, body);
  if (!rej.ok()) Reject(proto::RejectOf(rej), m.identity, rej.message());
  return rej.ok();
}

void ServerSocket::Wait(int timeout_ms) {
  zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                             {relays_ ? relays_->handle() : nullptr, 0, ZMQ_POLLIN, 0}};
  proto::PollIn(items, relays_ ? 2 : 1, timeout_ms);
}

void ServerSocket::CountIn(size_t bytes) {
  bytes_in_ += bytes;
  if (wire_metrics_) wire_metrics_->bytes_in->Increment(static_cast<double>(bytes));
}

void ServerSocket::CountOut(size_t bytes) {
  bytes_out_ += bytes;
  if (wire_metrics_) wire_metrics_->bytes_out->Increment(static_cast<double>(bytes));
}

bool ServerSocket::DrainOne(zmq::socket_t& socket, bool relayed, proto::RawMessage* m,
                            proto::RecvStatus* status) {
  *status = relayed ? proto::ReceiveRelayed(socket, m) : proto::Receive(socket, true, m);
  if (*status == proto::RecvStatus::kNone) return false;
  CountIn(m->bytes);
  return true;
}

void ServerSocket::Drain(int max, const std::function<bool(proto::RawMessage&)>& handle) {
  // Direct peers and relays in turn, until both are empty or `max` is handled.
  bool direct_empty = false, relays_empty = !relays_;
  for (int k = 0; k < max && !(direct_empty && relays_empty);) {
    for (const bool relayed : {false, true}) {
      if (relayed ? relays_empty : direct_empty) continue;
      proto::RawMessage m;
      proto::RecvStatus st{};
      if (!DrainOne(relayed ? *relays_ : socket_, relayed, &m, &st)) {
        (relayed ? relays_empty : direct_empty) = true;
        continue;
      }
      ++k;
      if (st == proto::RecvStatus::kBadFrames) {
        Reject(proto::Reject::kTruncated, m.identity, "a message with the wrong number of frames");
        continue;
      }
      if (!relayed && proto::IsRelayedIdentity(m.identity)) {
        // Not answered: the answer would go to the worker behind the relay.
        Reject(proto::Reject::kInvalid, m.identity,
               "a direct peer under a relayed worker's identity (its own routing id starts "
               "with 'R')");
        continue;
      }
      if (!handle(m)) return;
    }
  }
}

nlohmann::ordered_json ServerSocket::RejectsJson() const {
  nlohmann::ordered_json j;
  for (int k = 0; k < proto::kRejectKinds; ++k) {
    j[proto::RejectName(proto::RejectAt(k))] = rejects_.count(proto::RejectAt(k));
  }
  return j;
}

nlohmann::ordered_json ServerSocket::AuthJson() const {
  const proto::ZapAuthenticator::Counts c =
      zap_ ? zap_->counts() : proto::ZapAuthenticator::Counts{};
  return {{"curve", zap_ != nullptr}, {"allowed", c.allowed},
          {"denied", c.denied},       {"handshake_failed", c.handshake_failed},
          {"no_curve", c.no_curve},   {"wrong_server_key", c.wrong_server_key}};
}

// A client without CURVE retries ~10 times a second: hence the 5 s.
void ServerSocket::LogAuthFailures(int64_t now, bool force) {
  PublishAuth();
  if (!zap_ || (!force && now - zap_logged_ms_ < 5000)) return;
  const proto::ZapAuthenticator::Counts c = zap_->counts();
  if (c.denied == zap_logged_.denied && c.handshake_failed == zap_logged_.handshake_failed) return;
  if (c.denied != zap_logged_.denied) {
    spdlog::warn("CURVE denied {} connection(s) since the last report ({} in all); latest: {}",
                 c.denied - zap_logged_.denied, c.denied, zap_->last_denial());
  }
  if (c.handshake_failed != zap_logged_.handshake_failed) {
    spdlog::warn(
        "CURVE: {} failed handshake(s) since the last report ({} in all: {} without CURVE, {} "
        "with a wrong server key, {} other); latest: {}",
        c.handshake_failed - zap_logged_.handshake_failed, c.handshake_failed, c.no_curve,
        c.wrong_server_key, c.handshake_failed - c.no_curve - c.wrong_server_key,
        zap_->last_handshake_failure());
  }
  zap_logged_ = c;
  zap_logged_ms_ = now;
}

void ServerSocket::LogAuthSummary() {
  if (!zap_) return;
  LogAuthFailures(common::NowMs(), /*force=*/true);
  const auto c = zap_->counts();
  spdlog::info("CURVE: {} connection(s) allowed, {} denied by key, {} failed handshakes", c.allowed,
               c.denied, c.handshake_failed);
}

void ServerSocket::AttachMetrics(metrics::Exporter* exporter) {
  if (exporter == nullptr) return;
  std::vector<std::string> kinds;
  for (int k = 0; k < proto::kRejectKinds; ++k)
    kinds.emplace_back(proto::RejectName(proto::RejectAt(k)));
  metrics::WireCounters c = metrics::WireCounters::Register(exporter->registry(), kinds);
  c.bytes_in->Increment(static_cast<double>(bytes_in_));
  c.bytes_out->Increment(static_cast<double>(bytes_out_));
  for (int k = 0; k < proto::kRejectKinds; ++k) {
    c.rejected[static_cast<size_t>(k)]->Increment(
        static_cast<double>(rejects_.count(proto::RejectAt(k))));
  }
  wire_metrics_ = c;
  rejects_.Observe([c](proto::Reject r) {
    c.rejected[static_cast<size_t>(proto::RejectIndex(r))]->Increment();
  });
  // Registered without CURVE too (always 0 then), so that queries find them.
  auto& failures = prometheus::BuildCounter()
                       .Name("strider_auth_failures_total")
                       .Help(
                           "CURVE connections refused, by kind: denied (key not allowed), "
                           "handshake_failed (all failed handshakes), of which no_curve and "
                           "wrong_server_key")
                       .Register(exporter->registry());
  auto& allowed = prometheus::BuildCounter()
                      .Name("strider_auth_allowed_total")
                      .Help("CURVE connections let in (the key was on the allow list)")
                      .Register(exporter->registry());
  auth_metrics_ = AuthCounters{&allowed.Add({}), &failures.Add({{"kind", "denied"}}),
                               &failures.Add({{"kind", "handshake_failed"}}),
                               &failures.Add({{"kind", "no_curve"}}),
                               &failures.Add({{"kind", "wrong_server_key"}})};
  PublishAuth();
}

void ServerSocket::PublishAuth() {
  if (!zap_ || !auth_metrics_) return;
  const proto::ZapAuthenticator::Counts c = zap_->counts();
  const proto::ZapAuthenticator::Counts& p = auth_published_;
  auto add = [](prometheus::Counter* counter, uint64_t now, uint64_t before) {
    if (now > before) counter->Increment(static_cast<double>(now - before));
  };
  add(auth_metrics_->allowed, c.allowed, p.allowed);
  add(auth_metrics_->denied, c.denied, p.denied);
  add(auth_metrics_->handshake_failed, c.handshake_failed, p.handshake_failed);
  add(auth_metrics_->no_curve, c.no_curve, p.no_curve);
  add(auth_metrics_->wrong_server_key, c.wrong_server_key, p.wrong_server_key);
  auth_published_ = c;
}

}  // namespace strider::coordinator
