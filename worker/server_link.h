// A worker's end of the transport, one for the ES worker and the A3C learner:
// a DEALER connection to the coordinator (or parameter server) that sends
// with the run's header and heartbeats; when the server goes silent for three
// heartbeats it plans a new socket after a jittered exponential back-off (a
// new socket resolves the host name again), and keeps listening on the old
// one meanwhile: if ZeroMQ gets that one through by itself, no new one is made.
//
//   ServerLink link(options.connection, "coordinator", [&] { link.Send(wire::HELLO, hello); });
//   link.Connect();
//   while (...) {
//     if (!link.Drain(5, [&](proto::RawMessage& m) { ...; return true; })) break;
//     if (!link.Tick(heartbeat_ms)) return link.GaveUp();  // no server for give_up_after_ms
//   }
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <zmq.hpp>

#include "metrics/wire_counters.h"
#include "metrics/worker_counters.h"
#include "proto/codec.h"
#include "proto/curve_keys.h"
#include "proto/transport.h"
#include "run/health_file.h"
#include "worker/connection_options.h"

namespace strider::worker {

// host:pid, the default name a worker gives itself in HELLO.
std::string DefaultWorkerName();

class ServerLink {
 public:
  // `hello` registers over a new socket: it sends HELLO through Send().
  // `server` is what the other end is called in log lines.
  ServerLink(ConnectionOptions options, std::string server, std::function<void()> hello);

  // A new socket, then hello().
  void Connect();
  void Send(wire::Kind kind, const google::protobuf::MessageLite& body);
  // The last message: BYE, which the socket delivers on close (up to
  // proto::kByeLingerMs) rather than dropping it.
  void SayBye();
  const std::string& run_id() const { return run_id_; }
  // On WELCOME: the run it names, and the back-off starts again from its floor.
  void Welcomed(const std::string& run_id);

  // Waits up to timeout_ms for input, then hands each message that arrived to
  // `handle`; wrongly framed ones are counted and dropped. Returns false as
  // soon as `handle` does.
  bool Drain(int timeout_ms, const std::function<bool(proto::RawMessage&)>& handle);

  // The header of a message from the server for the worker to handle, which
  // also notes that the server is alive; none when the link handled the
  // message itself, as it does for every worker alike: a header that does
  // not decode (counted, logged), a HEARTBEAT, a REJECT that asks to
  // register again (hello()), or one for good and a protocol version this
  // worker does not speak, after which refused() is true and the worker
  // exits with refusal().
  std::optional<wire::Header> Triage(const proto::RawMessage& m);
  // Triage, and a WELCOME as well, which every worker answers alike: its body
  // decoded and handed to `on_welcome` (one that does not decode is dropped).
  template <typename OnWelcome>
  std::optional<wire::Header> Triage(const proto::RawMessage& m, OnWelcome&& on_welcome) {
    std::optional<wire::Header> h = Triage(m);
    if (!h || h->kind() != wire::WELCOME) return h;
    DecodeThen<wire::Welcome>(m, on_welcome);
    return std::nullopt;
  }
  // Why the server will not have this worker (kInvalidArgument: the worker
  // was started wrong, for another algorithm or another protocol version);
  // Ok before.
  const Status& refusal() const { return refusal_; }
  bool refused() const { return !refusal_.ok(); }
  // What a worker whose Tick returned false exits with (kUnavailable).
  Status GaveUp() const;
  // Decodes a message's body as a T within the link's limits and hands it to
  // `handle`; a body that does not decode is dropped.
  template <typename T, typename Handle>
  void DecodeThen(const proto::RawMessage& m, Handle&& handle) {
    T body;
    if (proto::DecodeBody(m.body, limits_, &body).ok()) handle(body);
  }

  // Heartbeats when nothing else was sent for heartbeat_ms, and plans and
  // makes reconnects. False once give_up_after_ms passed without the server,
  // counting only time this process ran: a gap between two calls longer than
  // three heartbeats and 2 s (the process was stopped, the machine suspended)
  // is logged and not counted as the server's silence.
  bool Tick(int64_t heartbeat_ms);

  proto::RejectCounters& rejects() { return rejects_; }
  // A message from the server that decoded but cannot be used (`why`: what
  // its conversion or validation said): counted as invalid and logged as
  // "dropped WHAT: WHY". The worker goes on without it.
  void DropUnusable(const std::string& what, const Status& why);
  // The worker's counters on /metrics (ConnectionOptions::metrics); none: off.
  const std::optional<metrics::WorkerCounters>& worker_metrics() const { return worker_metrics_; }
  const proto::WireLimits& limits() const { return limits_; }

 private:
  // Why a CURVE worker may never have heard from its server.
  std::string CurveHint() const;
  // Decodes a header; false if it is dropped (counted, logged) or of another
  // protocol version (refusal_ set).
  bool ReadHeader(const proto::RawMessage& m, wire::Header* header);
  // A REJECT: logged; for good: refusal_ set; otherwise hello() again.
  void OnReject(const std::string& body);

  ConnectionOptions o_;
  std::string server_;
  std::function<void()> hello_;
  zmq::context_t context_{1};
  std::unique_ptr<zmq::socket_t> socket_;
  proto::WireLimits limits_;
  proto::RejectCounters rejects_;
  std::optional<metrics::WireCounters> wire_metrics_;
  std::optional<metrics::WorkerCounters> worker_metrics_;
  std::string run_id_;
  Status refusal_ = Status::Ok();
  uint64_t seq_ = 0;
  int64_t last_heard_ms_ = 0, last_sent_ms_ = 0, last_contact_ms_ = 0;
  int64_t last_tick_ms_ = 0;  // the previous Tick; 0 = none yet
  run::HealthFile health_;    // beaten by every Tick
  int backoff_ms_ = 100;
  int64_t reconnect_at_ms_ = 0;  // when to replace the socket; 0 = not planned
  std::minstd_rand rng_{static_cast<uint32_t>(std::random_device{}())};
};

}  // namespace strider::worker
