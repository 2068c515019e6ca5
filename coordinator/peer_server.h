// The loop both servers run, around the part that differs (peer_service.h:
// the ES coordinator's generations and results, the A3C parameter server's
// pulls, pushes and report intervals):
//  - the start: a new run or --resume's (the service's state, then the
//    bind, the first checkpoint of a new run, the reporter, /metrics, the
//    endpoint files and on_listening, the listening line);
//  - every message: its header decoded against the run (one that does not
//    decode is rejected by its kind); HELLO admitted (the service's rules,
//    then room: beyond max_peers it is refused as "full") and answered with
//    WELCOME; a peer that has not said HELLO rejected; heartbeats noted;
//    BYE (the peer leaves, its standing kept); every other kind the
//    service's;
//  - every turn (Tick): the health file, liveness every tenth of a
//    heartbeat (silent peers presumed dead, the others beaten; messages left
//    queued are read first), the service's upkeep, CURVE's refusals logged;
//  - the end: a finished run's farewell (farewell.h), the service's last
//    work, the checkpoint a stopped run resumes from, and the last lines, or
//    after a failed write its last words (run_failure.h).
//
//   class Coordinator : PeerService<EsWorker> { PeerServer<EsWorker> server_{...,
//   *this}; ... }; return server_.Run();
//
// The service drives its turns from Serve (Poll, then Tick, as its loop
// needs) and sends through Send. Not thread-safe: one thread runs it all.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include <google/protobuf/message_lite.h>
#include <zmq.hpp>

#include "common/clock.h"
#include "coordinator/peer_service.h"
#include "coordinator/peer_table.h"
#include "coordinator/run_failure.h"
#include "coordinator/run_outcome.h"
#include "coordinator/run_reporter.h"
#include "coordinator/server_options.h"
#include "coordinator/server_socket.h"
#include "run/health_file.h"

namespace strider::coordinator {

// The part of PeerServer that does not depend on the peers' record.
class PeerServerBase {
 public:
  // `options` and `service` are borrowed for the server's life; `stop` is
  // the caller's (set on SIGINT and SIGTERM: checkpoint and stop).
  PeerServerBase(const ServerOptions& options, ServerNames names, const std::atomic<bool>& stop,
                 RunService& service);
  virtual ~PeerServerBase() = default;
  PeerServerBase(const PeerServerBase&) = delete;
  PeerServerBase& operator=(const PeerServerBase&) = delete;

  // Starts (or resumes), serves and ends the run: what RunEsCoordinator and
  // RunA3cServer return.
  RunOutcome Run();

  // Waits up to timeout_ms for messages, then handles up to 1000 (fewer once
  // the service is Done); the seconds spent handling them.
  double Poll(int timeout_ms);
  // One turn's upkeep (above), the service's Tick included.
  void Tick();
  // Polls and ticks until `wanted` peers are connected or the run is
  // stopped, logging how many have joined every 5 s (`flag` names the
  // option that asked, for the log); the seconds spent handling messages.
  double WaitForPeers(size_t wanted, const std::string& flag);

  // The reporter's Write (run_reporter.h); a failed write fails the run.
  void Write(int64_t step, const RunReport& report, const std::string& where,
             const std::string& line);
  // The service's checkpoint at its Position; false (and the run failed) if
  // the write failed.
  bool Checkpoint();
  // `checkpoint` as run_dir/checkpoints/best.pb; a failed write fails the run.
  void SaveBest(const google::protobuf::MessageLite& checkpoint);

  bool stopped() const { return stop_.load(); }
  bool failed() const { return failure_.failed(); }
  ServerSocket& socket() { return socket_; }
  const ServerSocket& socket() const { return socket_; }

 protected:
  // The peer-table side, in PeerServer: a received message; the liveness
  // walk at now_ms; the identities of the connected peers.
  virtual void Handle(proto::RawMessage& m) = 0;
  virtual void WalkPeers(int64_t now_ms) = 0;
  virtual std::set<std::string> Identities() const = 0;
  virtual size_t Connected() const = 0;

  // A HELLO from a new peer while `connected` are held: if that is the
  // socket's max_peers(), it is refused (counted as "full", a fatal REJECT
  // saying why, logged at once and then at most every 10 s) and true is
  // returned.
  bool RefuseIfFull(const std::string& identity, size_t connected);
  // A message refused by the loop: from a peer that has not said HELLO, or
  // of a kind the service does not take.
  void RejectUnregistered(const std::string& identity);
  void RejectKind(const std::string& identity, wire::Kind kind);
  void LogLeft(const std::string& name) const;

  const ServerNames names_;

 private:
  // Starts or resumes the run, binds, writes a new run's first checkpoint and
  // opens the reporter: Ok, or why not (logged), with its kind.
  Status Open();
  // Writes the endpoints to run_dir (for scripts and tests) and calls
  // on_listening.
  void Announce();
  // Handles up to `max` received messages; backlog_ if it stopped at max.
  void Drain(int max);

  const ServerOptions& options_;
  const std::atomic<bool>& stop_;
  RunService& service_;
  run::HealthFile health_;  // beaten by every Tick
  ServerSocket socket_;
  std::optional<RunReporter> reporter_;  // opened by Open
  RunFailure failure_;           // the write that failed and stopped the run, the last checkpoint
  int64_t peers_walked_ms_ = 0;  // the last liveness walk
  bool backlog_ = false;         // the last Drain left messages queued
  int64_t full_logged_ms_ = -1;  // when a refusal as full was last logged
  uint64_t full_logged_ = 0;     // refusals as full counted then
};

template <typename Role>
class PeerServer : public PeerServerBase {
 public:
  PeerServer(const ServerOptions& options, ServerNames names, const std::atomic<bool>& stop,
             PeerService<Role>& service)
      : PeerServerBase(options, std::move(names), stop, service), service_(service) {}

  PeerTable<Role>& peers() { return peers_; }
  const PeerTable<Role>& peers() const { return peers_; }

  // Sends through the socket (ServerSocket::Send) and notes it: a peer is
  // beaten only after a heartbeat with nothing sent to it.
  void Send(const std::string& identity, wire::Kind kind, const google::protobuf::MessageLite& body,
            zmq::message_t* shared_tail = nullptr) {
    socket().Send(identity, kind, body, shared_tail);
    peers_.Sent(identity, common::NowMs());
  }

 private:
  void Handle(proto::RawMessage& m) override {
    wire::Header h;
    if (!socket().DecodeHeader(m, &h)) return;
    if (h.kind() == wire::HELLO) return Hello(m);
    Role* peer = peers_.Find(m.identity);
    if (peer == nullptr) return RejectUnregistered(m.identity);
    peers_.Seen(*peer, common::NowMs());
    switch (h.kind()) {
      case wire::HEARTBEAT:
        return;
      case wire::BYE:
        LogLeft(peer->name);
        service_.Left(m.identity, *peer);
        peers_.Depart(m.identity);
        return;
      default:
        if (!service_.Handle(m, h.kind(), *peer)) RejectKind(m.identity, h.kind());
    }
  }

  void Hello(const proto::RawMessage& m) {
    wire::Hello hello;
    if (!socket().DecodeBody(m, &hello)) return;
    if (Status s = service_.Admit(m.peer_key, hello); !s.ok()) {
      return socket().Reject(proto::Reject::kUnexpected, m.identity, s.message(), /*fatal=*/true);
    }
    if (peers_.Find(m.identity) == nullptr && RefuseIfFull(m.identity, peers_.size())) return;
    // Saying HELLO again wipes no record, nor does leaving, or being
    // presumed dead, first.
    auto [peer, is_new] = peers_.Join(m.identity, hello.worker_name().substr(0, 128), m.peer_key,
                                      common::NowMs(), service_.NewPeer());
    wire::Welcome welcome;
    welcome.set_run_id(socket().run_id());
    service_.Joined(m.identity, peer, is_new, &welcome);
    Send(m.identity, wire::WELCOME, welcome);
  }

  void WalkPeers(int64_t now_ms) override {
    peers_.Tick(
        now_ms, service_.heartbeat_ms(),
        [&](const std::string& identity, const Role& peer, int64_t silent_ms) {
          service_.Dead(identity, peer, silent_ms);
        },
        [&](const std::string& identity) { Send(identity, wire::HEARTBEAT, wire::Heartbeat{}); });
  }

  size_t Connected() const override { return peers_.size(); }

  std::set<std::string> Identities() const override {
    std::set<std::string> ids;
    for (const auto& [identity, peer] : peers_) ids.insert(identity);
    return ids;
  }

  PeerService<Role>& service_;
  PeerTable<Role> peers_;
};

}  // namespace strider::coordinator
