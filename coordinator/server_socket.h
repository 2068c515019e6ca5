// The servers' end of the transport, one for the ES coordinator and the A3C
// parameter server (and a relay's front): a ROUTER socket bound under the
// bind-security rule, with TCP keepalive and optional CURVE; messages framed
// with the run's header; byte totals; rejected messages counted by kind (and
// a reply where the peer can act on it) and logged without letting a flood
// flood the log. What a message means, and who may send it, is the loop's
// (peer_server.h).
//
//   ServerSocket s(limits);
//   if (Status st = s.Bind({bind, curve, insecure, heartbeat_ms, "worker"}); !st.ok()) ...
//   while (...) { s.Wait(5); s.Drain(1000, [&](proto::RawMessage& m) { ...; return true; }); }
//
// With a relay endpoint (ServerSocketOptions::relay_bind) a second ROUTER
// takes relays' connections (relay/relay.h), each carrying many workers:
// their messages come and go under relayed identities (proto::
// RelayedIdentity), and Send, Drain and Reject treat them as any peer's.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "base/status.h"
#include "metrics/exporter.h"
#include "metrics/wire_counters.h"
#include "proto/codec.h"
#include "proto/curve_keys.h"
#include "proto/security.h"
#include "proto/transport.h"

namespace strider::coordinator {

// A mark in a server's time and traffic, where a report's span starts (an
// ES generation, an A3C report interval): seconds and bytes since then.
struct TrafficMark {
  std::chrono::steady_clock::time_point time = std::chrono::steady_clock::now();
  uint64_t bytes_in = 0, bytes_out = 0;  // the socket's totals then
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - time).count();
  }
};

struct ServerSocketOptions {
  std::string bind;
  std::optional<proto::CurveServerKeys> curve;
  bool insecure = false;  // allow a non-loopback bind without CURVE
  int64_t heartbeat_ms = 1000;
  std::string peers = "worker";  // what the clients are called in log lines
  // The most peers held at once (0: as many as the descriptor limit allows,
  // proto/descriptor_limit.h): max_peers(), what the loop admits.
  int max_peers = 0;
  // Also bind this endpoint for relays (empty: none), under the same
  // security rule and CURVE keys: an allowed relay key lets a relay in.
  std::string relay_bind;
};

class ServerSocket {
 public:
  explicit ServerSocket(const proto::WireLimits& limits = {});

  // Raises the process's descriptor limit (logged, with the peers it allows),
  // checks the bind against the security rule, turns CURVE on if asked,
  // binds. The error says what was wrong and how to fix it.
  Status Bind(const ServerSocketOptions& options);
  // The most peers this server holds (ServerSocketOptions::max_peers, or what
  // the descriptor limit allows).
  int max_peers() const { return max_peers_; }
  // The endpoint as bound (a bind to port * picks the port).
  const std::string& endpoint() const { return endpoint_; }
  // The relay endpoint as bound (empty: none).
  const std::string& relay_endpoint() const { return relay_endpoint_; }

  void set_run_id(std::string id) { run_id_ = std::move(id); }
  const std::string& run_id() const { return run_id_; }
  const proto::WireLimits& limits() const { return limits_; }

  // Sends a message with the run's header, and `shared_tail` as the second
  // frame of its body if given (proto::Send); returns the bytes sent (0: dropped).
  size_t Send(const std::string& identity, wire::Kind kind,
              const google::protobuf::MessageLite& body, zmq::message_t* shared_tail = nullptr);
  // Sends raw frames, the first naming the peer (a relay's answers, passed
  // on unread); the bytes sent, 0 if dropped.
  size_t Forward(std::vector<zmq::message_t>& frames);
  // The direct socket, to poll beside other sockets (a relay's).
  zmq::pollitem_t PollItem() { return {socket_.handle(), 0, ZMQ_POLLIN, 0}; }

  // Counts a rejected message by kind and logs the first few of each kind, then
  // every 1000th. Unexpected and wrong-run messages (and `fatal` ones) get a
  // REJECT reply: the peer can register again, or must stop.
  void Reject(proto::Reject kind, const std::string& identity, const std::string& why,
              bool fatal = false);
  // The same, fatal, and not logged: for refusals the caller logs its own
  // way (a server that is full).
  void Refuse(proto::Reject kind, const std::string& identity, const std::string& why);

  // Decodes a received message's header (proto::DecodeHeader with this
  // socket's limits and run id) or its body; one that does not decode is
  // rejected by its kind. False: rejected.
  bool DecodeHeader(const proto::RawMessage& m, wire::Header* header);
  bool DecodeBody(const proto::RawMessage& m, google::protobuf::MessageLite* body);

  // The server's last messages (the BYEs at the end of a run) leave before
  // its sockets close: closing waits up to `ms` for what is still queued
  // (ZMQ_LINGER) instead of dropping it, which under load could lose a
  // BYE and leave its worker waiting for a coordinator that is gone.
  void LingerOnClose(int ms);

  // Waits up to timeout_ms for input (a signal ends the wait early).
  void Wait(int timeout_ms);
  // Hands up to `max` received messages to `handle`, which returns false to
  // stop early; wrongly framed ones are rejected as truncated.
  void Drain(int max, const std::function<bool(proto::RawMessage&)>& handle);

  // Traffic totals; they go into checkpoints and come back on resume.
  uint64_t bytes_in() const { return bytes_in_; }
  uint64_t bytes_out() const { return bytes_out_; }
  void RestoreTraffic(uint64_t in, uint64_t out) { bytes_in_ = in, bytes_out_ = out; }
  // Now, and the totals now.
  TrafficMark Mark() const { return {std::chrono::steady_clock::now(), bytes_in_, bytes_out_}; }

  const proto::RejectCounters& rejects() const { return rejects_; }
  // For a metrics row: {"garbage": n, ...} and {"curve": bool, "allowed": n, ...}.
  nlohmann::ordered_json RejectsJson() const;
  nlohmann::ordered_json AuthJson() const;
  // Refused connections (CURVE only): at once, then at most every 5 s unless forced.
  void LogAuthFailures(int64_t now_ms, bool force = false);
  // The run's last words on refused connections (CURVE only).
  void LogAuthSummary();

  // Counts this socket's bytes and rejections in `exporter`'s registry too,
  // from the totals so far (a resumed run's), and CURVE's authentications
  // (each LogAuthFailures call brings them up to date; 0 without CURVE).
  // Null: not.
  void AttachMetrics(metrics::Exporter* exporter);

 private:
  proto::WireLimits limits_;
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  std::optional<zmq::socket_t> relays_;  // the relay endpoint's, if bound
  // CURVE's ZAP handler, if on; declared after the socket, so destroyed first.
  std::unique_ptr<proto::ZapAuthenticator> zap_;
  proto::ZapAuthenticator::Counts zap_logged_;  // counts already logged
  int64_t zap_logged_ms_ = 0;
  proto::RejectCounters rejects_;
  std::array<uint64_t, proto::kRejectKinds> logged_{};
  std::string run_id_, endpoint_, relay_endpoint_, peers_ = "worker";
  uint64_t seq_ = 0, bytes_in_ = 0, bytes_out_ = 0;
  // /metrics (AttachMetrics): the wire counters, and CURVE's by kind with the
  // counts they were last brought up to.
  std::optional<metrics::WireCounters> wire_metrics_;
  struct AuthCounters {
    prometheus::Counter *allowed, *denied, *handshake_failed, *no_curve, *wrong_server_key;
  };
  std::optional<AuthCounters> auth_metrics_;
  proto::ZapAuthenticator::Counts auth_published_;
  void PublishAuth();
  // Applies the options every ROUTER of this server takes (limits, keepalive).
  void Configure(zmq::socket_t& socket, int64_t heartbeat_ms);
  // Bytes received and sent: the totals, and /metrics if attached.
  void CountIn(size_t bytes);
  void CountOut(size_t bytes);
  // One message from `socket` (the relay socket if `relayed`) into `m`,
  // counted; false when none waits.
  bool DrainOne(zmq::socket_t& socket, bool relayed, proto::RawMessage* m,
                proto::RecvStatus* status);
  int max_peers_ = 0;
};

}  // namespace strider::coordinator
