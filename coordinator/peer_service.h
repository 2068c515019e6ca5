// What an algorithm's server gives the peer-serving loop (peer_server.h):
// the ES coordinator and the A3C parameter server are each one of these.
// RunService is its run: how it starts or resumes, where it is, how it is
// checkpointed, its loop's turns, its end. PeerService adds its peers: whom
// it admits, what a registration resets and says back, the messages of its
// own kinds, and what a peer's leaving or death undoes. The loop owns the
// rest (the socket, decoding, HELLO, heartbeats, BYE, liveness, the run
// folder's reporter, the last words). Every hook is called from the loop's
// one thread.
#pragma once

#include <cstdint>
#include <string>

#include "base/status.h"
#include "coordinator/server_socket.h"
#include "proto/transport.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

// What a server is called, and the one difference in how its run ends.
struct ServerNames {
  std::string server;    // "coordinator": "<server> of run R listening on E; run folder D"
  std::string a_server;  // "a coordinator": "<a_server> does not take messages of kind K"
  std::string run;       // "run": the last lines, "<run> R finished after <position>"
  std::string peer;      // "worker": its peers in log lines ("worker w1 left")
  // A finished run's last checkpoint is written by the loop, at the very end
  // (A3C: after the final evaluation); false: the algorithm wrote it (ES:
  // with the last generation).
  bool checkpoint_when_finished = false;
};

class RunService {
 public:
  virtual ~RunService() = default;

  // A new run (warm-started from `init_from` if not empty) or --resume's
  // (from run_dir's checkpoint; `fall_back` as in ServerOptions): the
  // algorithm's state, and `socket`'s run id (and, resumed, its traffic
  // totals). An error is logged and the run ends before it binds.
  virtual Status StartNew(const std::string& init_from, ServerSocket* socket) = 0;
  virtual Status Resume(const std::string& run_dir, bool fall_back, ServerSocket* socket) = 0;
  // The run's heartbeat interval (its config's; asked once it has started).
  virtual int64_t heartbeat_ms() const = 0;
  // Where the run is: "generation 5", "1000 env steps" (checkpoints, the
  // stop line, the last words).
  virtual std::string Position() const = 0;
  // Writes the run's checkpoint to run_dir (run/run_files.h).
  virtual Status SaveCheckpoint(const std::string& run_dir) = 0;

  // The run: turns of PeerServer::Poll and PeerServer::Tick until Done(),
  // the stop flag or a failed write.
  virtual void Serve() = 0;
  // A turn's own upkeep (leases, held-back answers, evaluations, reports),
  // after the loop's, at `now_ms` (common::NowMs).
  virtual void Tick(int64_t now_ms) = 0;
  // The run is at its end (every generation, every env step).
  virtual bool Done() const = 0;
  // After Serve (and a finished run's farewell), before the last checkpoint:
  // the algorithm's last work (A3C: the final evaluation).
  virtual void Finish(bool finished) { (void)finished; }
  // What the listening line and the last line add after their own words
  // ("; 1234 parameters", ", 56 pushes (...)").
  virtual std::string ListeningNote() const { return {}; }
  virtual std::string ClosingNote() const { return {}; }
};

// `Role` is the server's record of a peer (peer_table.h).
template <typename Role>
class PeerService : public RunService {
 public:
  // A HELLO from a peer with CURVE key `key` (empty: none). An error refuses
  // it for good: a fatal REJECT with its message, counted as unexpected.
  virtual Status Admit(const std::string& key, const wire::Hello& hello) = 0;
  // The record of a peer the table does not know yet.
  virtual Role NewPeer() const = 0;
  // The peer registered, for the first time (`is_new`) or again: what a
  // registration resets, the log line, and the WELCOME's body (the loop sets
  // the run id and sends it).
  virtual void Joined(const std::string& identity, Role& peer, bool is_new,
                      wire::Welcome* welcome) = 0;
  // A message from a registered peer of a kind the loop does not serve
  // (HELLO, HEARTBEAT and BYE it does), its header decoded. False: the server
  // takes no messages of `kind` (the loop rejects it).
  virtual bool Handle(const proto::RawMessage& m, wire::Kind kind, Role& peer) = 0;
  // The peer said BYE (the loop logs it), or was presumed dead, silent for
  // `silent_ms` (the service logs it); it is removed from the table after.
  virtual void Left(const std::string& identity, Role& peer) = 0;
  virtual void Dead(const std::string& identity, const Role& peer, int64_t silent_ms) = 0;
};

}  // namespace strider::coordinator
