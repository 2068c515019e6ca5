#include "coordinator/peer_server.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include <spdlog/spdlog.h>

#include "coordinator/farewell.h"
#include "run/atomic_file.h"
#include "run/run_files.h"

namespace strider::coordinator {

PeerServerBase::PeerServerBase(const ServerOptions& options, ServerNames names,
                               const std::atomic<bool>& stop, RunService& service)
    : names_(std::move(names)),
      options_(options),
      stop_(stop),
      service_(service),
      health_(options.health_file) {}

Status PeerServerBase::Open() {
  const Status started = options_.resume
                             ? service_.Resume(options_.run_dir, options_.fall_back, &socket_)
                             : service_.StartNew(options_.init_from, &socket_);
  if (!started.ok()) {
    spdlog::error("{}", started.message());
    return started;
  }
  const ServerSocketOptions bind{options_.bind,           options_.curve, options_.insecure,
                                 service_.heartbeat_ms(), names_.peer,    options_.max_peers,
                                 options_.relay_bind};
  if (Status s = socket_.Bind(bind); !s.ok()) {
    spdlog::error("{}", s.message());
    return s;
  }
  // A new run's first checkpoint: a run can always resume.
  if (!options_.resume && !Checkpoint()) return failure_.failure();
  socket_.AttachMetrics(options_.metrics.get());
  auto opened = RunReporter::Open(options_.run_dir, options_.quiet, options_.metrics);
  if (!opened.ok()) {
    const Status s = opened.status().Context("tensorboard");
    spdlog::error("{}; check that the run folder is writable and has free space", s.message());
    return s;
  }
  reporter_.emplace(std::move(*opened));
  Announce();
  return Status::Ok();
}

void PeerServerBase::Announce() {
  (void)run::WriteFileAtomically(options_.run_dir + "/endpoint", socket_.endpoint() + "\n");
  if (!socket_.relay_endpoint().empty()) {
    (void)run::WriteFileAtomically(options_.run_dir + "/relay-endpoint",
                                   socket_.relay_endpoint() + "\n");
  }
  if (options_.on_listening) options_.on_listening(socket_.endpoint());
}

RunOutcome PeerServerBase::Run() {
  if (Status s = Open(); !s.ok()) return {.status = s};
  spdlog::info("{} of run {} listening on {}; run folder {}{}", names_.server, socket_.run_id(),
               socket_.endpoint(), options_.run_dir, service_.ListeningNote());
  service_.Serve();
  const bool finished = service_.Done() && !failed();
  // BYE only when the run is over: after a stop, peers wait for the resume.
  if (finished) SayFarewell(socket_, Identities(), 2 * service_.heartbeat_ms(), names_.peer);
  service_.Finish(finished);
  if (!failed() && (!finished || names_.checkpoint_when_finished) && Checkpoint() && !finished) {
    spdlog::info("stopping at {}: checkpoint written, resume with --resume", service_.Position());
  }
  if (failed()) {
    spdlog::error("{}", failure_.LastWords(names_.run + " " + socket_.run_id(), service_.Position(),
                                           options_.run_dir));
    socket_.LogAuthSummary();
    return {.status = failure_.failure()};
  }
  spdlog::info("{} {} {} after {}{}; rejected messages: {}", names_.run, socket_.run_id(),
               finished ? "finished" : "stopped", service_.Position(), service_.ClosingNote(),
               socket_.rejects().Summary());
  socket_.LogAuthSummary();
  return {.status = Status::Ok(), .finished = finished};
}

double PeerServerBase::Poll(int timeout_ms) {
  socket_.Wait(timeout_ms);
  const auto t0 = std::chrono::steady_clock::now();
  Drain(1000);
  return common::SecondsSince(t0);
}

void PeerServerBase::Drain(int max) {
  int n = 0;
  socket_.Drain(max, [this, &n](proto::RawMessage& m) {
    ++n;
    Handle(m);
    return !service_.Done();
  });
  backlog_ = n >= max;
}

void PeerServerBase::Tick() {
  health_.Beat();
  const int64_t now = common::NowMs();
  // The peers are walked every tenth of a heartbeat, not on every turn of
  // the loop: with ten thousand of them the walk costs more than a turn.
  if (now - peers_walked_ms_ >= std::max<int64_t>(1, service_.heartbeat_ms() / 10)) {
    // Silence is judged on what has arrived: with messages still queued (the
    // last drain stopped at its limit), they are read first, else a peer
    // whose heartbeat waits in the queue would be presumed dead, come back
    // with a HELLO, and add to the load that queued it.
    if (backlog_) Drain(100000);
    peers_walked_ms_ = common::NowMs();
    WalkPeers(peers_walked_ms_);
  }
  service_.Tick(now);
  socket_.LogAuthFailures(now);
}

double PeerServerBase::WaitForPeers(size_t wanted, const std::string& flag) {
  if (Connected() >= wanted) return 0;
  spdlog::info("waiting for {} {}s to join before starting ({})", wanted, names_.peer, flag);
  double busy = 0;
  int64_t logged_ms = common::NowMs();
  while (Connected() < wanted && !stopped()) {
    busy += Poll(50);
    Tick();
    if (common::NowMs() - logged_ms >= 5000) {
      logged_ms = common::NowMs();
      spdlog::info("{} of {} {}s joined; waiting ({})", Connected(), wanted, names_.peer, flag);
    }
  }
  if (!stopped()) spdlog::info("{} {}s joined: starting", Connected(), names_.peer);
  return busy;
}

void PeerServerBase::Write(int64_t step, const RunReport& report, const std::string& where,
                           const std::string& line) {
  if (Status st = reporter_->Write(step, report, where, line); !st.ok()) failure_.Fail(st);
}

bool PeerServerBase::Checkpoint() {
  const std::string position = service_.Position();
  return failure_.Checkpointed(position, service_.SaveCheckpoint(options_.run_dir));
}

void PeerServerBase::SaveBest(const google::protobuf::MessageLite& checkpoint) {
  const std::string path = options_.run_dir + "/checkpoints/best.pb";
  if (Status st = run::WriteCheckpointFile(path, checkpoint); !st.ok()) {
    failure_.Fail("best checkpoint", st);
  }
}

bool PeerServerBase::RefuseIfFull(const std::string& identity, size_t connected) {
  const int most = socket_.max_peers();
  if (most <= 0 || connected < static_cast<size_t>(most)) return false;
  const std::string& peer = names_.peer;
  socket_.Refuse(proto::Reject::kFull, identity,
                 "the server is full: it holds " + std::to_string(connected) + " " + peer +
                     "s, its most (--max-peers or its open-file limit); try another "
                     "coordinator, or later");
  const uint64_t n = socket_.rejects().count(proto::Reject::kFull);
  const int64_t now = common::NowMs();
  // At once, then at most every 10 s: a crowd at the door must not flood the log.
  if (full_logged_ms_ < 0 || now - full_logged_ms_ >= 10000) {
    spdlog::warn(
        "refused {} new {}(s) since the last report ({} in all): {} {}s held, the most this "
        "server holds; raise --max-peers or the open-file limit (`ulimit -n`), or start "
        "another coordinator",
        n - full_logged_, peer, n, connected, peer);
    full_logged_ms_ = now;
    full_logged_ = n;
  }
  return true;
}

void PeerServerBase::RejectUnregistered(const std::string& identity) {
  socket_.Reject(proto::Reject::kUnexpected, identity,
                 "message from an unregistered peer; send HELLO first");
}

void PeerServerBase::RejectKind(const std::string& identity, wire::Kind kind) {
  socket_.Reject(proto::Reject::kUnexpected, identity,
                 names_.a_server + " does not take messages of kind " + wire::Kind_Name(kind));
}

void PeerServerBase::LogLeft(const std::string& name) const {
  spdlog::info("{} {} left", names_.peer, name);
}

}  // namespace strider::coordinator
