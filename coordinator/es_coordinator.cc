#include "coordinator/es_coordinator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/clock.h"
#include "coordinator/es_dispatch.h"
#include "coordinator/es_report.h"
#include "coordinator/es_run_record.h"
#include "coordinator/es_state.h"
#include "coordinator/es_verifier.h"
#include "coordinator/farewell.h"
#include "coordinator/run_failure.h"
#include "coordinator/run_reporter.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "proto/convert.h"
#include "run/health_file.h"
#include "run/run_files.h"

namespace strider::coordinator {
namespace {

using Clock = std::chrono::steady_clock;
using common::NowMs;

class Coordinator {
 public:
  Coordinator(const CoordinatorOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        stop_(stop),
        state_(o.config),
        dispatch_(
            {options_, scheduler_, state_, workers_,
             [this](const std::string& identity, const wire::WorkUnit& unit, zmq::message_t* data) {
               SendTo(identity, wire::WORK_UNIT, unit, data);
             }}),
        verifier_({options_, scheduler_, state_, socket_, workers_, record_.totals}) {}

  RunOutcome Run();

 private:
  bool Start();
  void StartGeneration();
  void Poll(int timeout_ms);
  void Handle(proto::RawMessage& m);
  void HandleResult(const std::string& identity, const wire::UnitResult& r);
  void Tick();
  void WalkPeers(int64_t now);
  void WaitForWorkers();
  // Handles up to `max` received messages; backlog_ if it stopped at max.
  void Drain(int max);
  void FinishGeneration();
  bool Checkpoint();
  bool failed() const { return failure_.failed(); }
  void SaveBest(const GenerationStats& s);
  void Reject(proto::Reject kind, const std::string& identity, const std::string& why) {
    socket_.Reject(kind, identity, why);
  }
  void SendTo(const std::string& identity, wire::Kind kind,
              const google::protobuf::MessageLite& body, zmq::message_t* shared_tail = nullptr);

  CoordinatorOptions options_;
  const std::atomic<bool>& stop_;                        // set by the caller: checkpoint and stop
  run::HealthFile health_{options_.server.health_file};  // beaten by every Tick
  EsState state_;
  UnitScheduler scheduler_;
  ServerSocket socket_;
  // A hoarder cut off gets nothing back by going silent and saying HELLO again.
  PeerTable<EsWorker> workers_;
  EsRunRecord record_;  // steps, episodes, seconds, best evaluation (checkpointed)
  EsDispatch dispatch_;

  TrafficMark generation_start_;  // when the generation started, and the traffic then
  // Coordinator work this generation, outside poll waits: handling messages,
  // the tick and the dispatch, the update.
  double busy_seconds_ = 0;
  double cpu_at_start_ = 0;      // the loop thread's CPU time when the generation started
  int64_t peers_walked_ms_ = 0;  // the last liveness walk (WalkPeers)
  bool backlog_ = false;         // the last Drain left messages queued
  std::optional<RunReporter> reporter_;
  RunFailure failure_;   // the write that failed and stopped the run, the last checkpoint
  EsVerifier verifier_;  // verified units, the referee, liars
};

void Coordinator::SendTo(const std::string& identity, wire::Kind kind,
                         const google::protobuf::MessageLite& body, zmq::message_t* shared_tail) {
  socket_.Send(identity, kind, body, shared_tail);
  workers_.Sent(identity, NowMs());
}

bool Coordinator::Start() {
  const Status started = options_.server.resume
                             ? ResumeEsRun(options_.server.run_dir, options_.server.fall_back,
                                           &state_, &record_, &socket_)
                             : StartEsRun(options_.server.init_from, &state_, &socket_);
  if (!started.ok()) return CannotStart(started);
  options_.config = state_.config();  // the checkpoint's, on resume
  if (options_.config.verify > 0 && !options_.referee) {
    spdlog::error(
        "config: verify = {} needs the coordinator's own evaluator, which this program "
        "does not give it; run `strider coordinator` or `strider train`",
        options_.config.verify);
    return false;
  }
  const auto generation_0 = [this] { return Checkpoint(); };
  return OpenRun(
      OpenRunOptionsOf(options_.server, options_.config.heartbeat_ms, "worker", generation_0),
      &socket_, &reporter_);
}

void Coordinator::StartGeneration() {
  scheduler_.StartGeneration(state_.generation(), state_.MakeUnits());
  verifier_.StartGeneration();
  dispatch_.Wake();
  generation_start_ = socket_.Mark();
  record_.generation_start = record_.totals;
  busy_seconds_ = 0;
  cpu_at_start_ = common::ThreadCpuSeconds();
}

void Coordinator::Handle(proto::RawMessage& m) {
  wire::Header h;
  if (!socket_.DecodeHeader(m, &h)) return;
  if (h.kind() == wire::HELLO) {
    wire::Hello hello;
    if (!socket_.DecodeBody(m, &hello)) return;
    if (!m.peer_key.empty() && verifier_.Banned(m.peer_key)) {
      return socket_.Reject(
          proto::Reject::kUnexpected, m.identity,
          "key " + m.peer_key + " returned false results in this run and gets no more work",
          /*fatal=*/true);
    }
    if (hello.algorithm() != wire::ALGO_ES) {
      return socket_.Reject(proto::Reject::kUnexpected, m.identity,
                            "this coordinator runs ES; start the worker without --algo a3c",
                            /*fatal=*/true);
    }
    if (workers_.Find(m.identity) == nullptr && socket_.RefuseIfFull(m.identity, workers_.size())) {
      return;
    }
    // Saying HELLO again wipes no record, nor does leaving, or being presumed
    // dead, first.
    EsWorker& w =
        workers_.Join(m.identity, hello.worker_name().substr(0, 128), m.peer_key, NowMs()).first;
    w.generation_sent = -1;
    w.wants = 0;
    spdlog::info("worker {} joined ({} connected)", w.name, workers_.size());
    wire::Welcome welcome;
    welcome.set_run_id(socket_.run_id());
    proto::ToWire(options_.config, welcome.mutable_config());
    return SendTo(m.identity, wire::WELCOME, welcome);
  }
  EsWorker* w = workers_.Find(m.identity);
  if (w == nullptr) {
    return Reject(proto::Reject::kUnexpected, m.identity,
                  "message from an unregistered peer; send HELLO first");
  }
  workers_.Seen(*w, NowMs());
  if (h.kind() != wire::HEARTBEAT) dispatch_.Wake();  // anything else may free or want work
  switch (h.kind()) {
    case wire::HEARTBEAT:
      return;
    case wire::WORK_REQUEST:
      if (w->wants < 1024) ++w->wants;
      dispatch_.Asked(m.identity);
      return;
    case wire::UNIT_RESULT: {
      wire::UnitResult r;
      if (!socket_.DecodeBody(m, &r)) return;
      return HandleResult(m.identity, r);
    }
    case wire::BYE:
      scheduler_.ReleaseWorker(m.identity);
      spdlog::info("worker {} left", w->name);
      workers_.Depart(m.identity);
      return;
    default:
      return Reject(proto::Reject::kUnexpected, m.identity,
                    "a coordinator does not take messages of kind " + wire::Kind_Name(h.kind()));
  }
}

// A result is looked up in the scheduler once (Check), checked and converted
// by the state once (CheckResult), then applied: stored, or handed to
// verification.
void Coordinator::HandleResult(const std::string& identity, const wire::UnitResult& r) {
  EsWorker& w = *workers_.Find(identity);
  if (scheduler_.BackedUpInPreviousGeneration(r.generation(), r.unit_id(), identity)) {
    ++record_.totals.late_backup_results;  // the slower copy of a backed-up unit: expected
    w.standing.Alive();
    return;
  }
  const Completion found = scheduler_.Check(r.generation(), r.unit_id(), identity);
  switch (found) {
    case Completion::kStale:
      return Reject(proto::Reject::kStale, identity,
                    "result for generation " + std::to_string(r.generation()) + ", now at " +
                        std::to_string(scheduler_.generation()));
    case Completion::kUnknownUnit:
      return Reject(proto::Reject::kInvalid, identity,
                    "unit id " + std::to_string(r.unit_id()) + " does not exist");
    case Completion::kNotHolder:
      return Reject(proto::Reject::kNotLeased, identity,
                    "result for unit " + std::to_string(r.unit_id()) + " from " + w.name +
                        ", which was not given it");
    case Completion::kAccepted:
    case Completion::kDuplicate:
    case Completion::kBackupDuplicate:
      break;
  }
  const UnitSpec& unit = scheduler_.unit(r.unit_id());
  auto checked = state_.CheckResult(unit, r);
  if (!checked.ok()) return Reject(proto::Reject::kInvalid, identity, checked.status().message());
  if (verifier_.verified(unit.id) && found == Completion::kAccepted) {
    return verifier_.Handle(identity, w, unit, r, *checked);
  }
  scheduler_.Apply(unit.id, identity, found);
  switch (found) {
    case Completion::kAccepted:
      break;
    case Completion::kBackupDuplicate:
      ++record_.totals.late_backup_results;
      w.standing.Alive();
      return;
    default:  // kDuplicate
      w.standing.Alive();
      return Reject(proto::Reject::kDuplicate, identity,
                    "unit " + std::to_string(r.unit_id()) + " is already complete");
  }
  w.standing.Accepted();
  verifier_.Store(unit, *checked, identity);
}

void Coordinator::Tick() {
  health_.Beat();
  const int64_t now = NowMs();
  const int64_t hb = options_.config.heartbeat_ms;
  // The peers are walked every tenth of a heartbeat, not on every turn of
  // the loop: with ten thousand of them the walk costs more than a turn.
  if (now - peers_walked_ms_ >= std::max<int64_t>(1, hb / 10)) {
    // Silence is judged on what has arrived: with messages still queued (the
    // last drain stopped at its limit), they are read first, else a peer
    // whose heartbeat waits in the queue would be presumed dead, come back
    // with a HELLO, and add to the load that queued it.
    if (backlog_) Drain(100000);
    WalkPeers(NowMs());
  }
  dispatch_.ExpireLeases(now);
  // Verification may have settled a unit, and a liar's units may be open again.
  if (options_.config.verify > 0 && verifier_.Tick()) dispatch_.Wake();
  socket_.LogAuthFailures(now);
}

// Liveness: the silent peers are presumed dead, the others beaten.
void Coordinator::WalkPeers(int64_t now) {
  peers_walked_ms_ = now;
  const int64_t hb = options_.config.heartbeat_ms;
  workers_.Tick(
      now, hb,
      [&](const std::string& identity, const EsWorker& w, int64_t silent_ms) {
        const int n = scheduler_.ReleaseWorker(identity);
        spdlog::warn("worker {} is silent for {} ms: presumed dead, {} unit(s) reassigned", w.name,
                     silent_ms, n);
        dispatch_.Wake();
      },
      [&](const std::string& identity) { SendTo(identity, wire::HEARTBEAT, wire::Heartbeat{}); });
}

bool Coordinator::Checkpoint() {
  return failure_.Checkpointed(
      "generation " + std::to_string(state_.generation()),
      run::SaveCheckpoint(options_.server.run_dir, MakeEsCheckpoint(state_, record_, socket_)));
}

// The parameters that were just evaluated (those of the finished generation)
// with the statistics they were evaluated under, as checkpoints/best.pb.
void Coordinator::SaveBest(const GenerationStats& s) {
  const wire::EsCheckpoint c = MakeEsBestCheckpoint(state_, record_, socket_, s.generation);
  const std::string path = options_.server.run_dir + "/checkpoints/best.pb";
  if (Status st = run::WriteCheckpointFile(path, c); !st.ok()) failure_.Fail("best checkpoint", st);
}

void Coordinator::FinishGeneration() {
  dispatch_.JudgeSlackers();
  record_.KeepEvaluated(state_);  // in case the evaluation is a new best
  const auto t0 = Clock::now();
  const GenerationStats s = state_.Update();
  busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  const double gen_seconds = generation_start_.seconds();
  const double elapsed = record_.elapsed();
  const double sps = static_cast<double>(s.train_steps + s.eval_steps) / gen_seconds;
  const bool new_best = s.eval_return && *s.eval_return > record_.best_eval;
  if (new_best) record_.best_eval = *s.eval_return;

  const EsGenerationFigures f{.stats = s,
                              .env_steps_total = record_.totals.env_steps,
                              .steps_per_second = sps,
                              .workers = static_cast<int>(workers_.size()),
                              .units_reassigned = scheduler_.reassigned(),
                              .units_backed_up = scheduler_.backups(),
                              .late_backup_results = record_.totals.late_backup_results,
                              .bytes_in = socket_.bytes_in() - generation_start_.bytes_in,
                              .bytes_out = socket_.bytes_out() - generation_start_.bytes_out,
                              .generation_seconds = gen_seconds,
                              .coordinator_busy_seconds = busy_seconds_,
                              .coordinator_cpu_seconds = common::ThreadCpuSeconds() - cpu_at_start_,
                              .elapsed_seconds = elapsed,
                              .rejected = socket_.RejectsJson(),
                              .auth = socket_.AuthJson(),
                              .peers = workers_.Json(),
                              .verify = verifier_.Json()};
  if (Status st = reporter_->Write(
          static_cast<int64_t>(s.generation), EsGenerationReport(options_.config, f),
          "of generation " + std::to_string(s.generation), EsGenerationLine(f));
      !st.ok()) {
    failure_.Fail(st);
  }
  if (!failed() &&
      (state_.generation() % static_cast<uint64_t>(options_.config.checkpoint_every) == 0 ||
       state_.finished())) {
    Checkpoint();
  }
  if (new_best && !failed()) SaveBest(s);
}

// --wait-workers N: no generation starts before N workers have joined (or
// the run is stopped); progress logged every 5 s.
void Coordinator::WaitForWorkers() {
  const auto wanted = static_cast<size_t>(std::max(0, options_.wait_workers));
  if (workers_.size() >= wanted) return;
  spdlog::info("waiting for {} workers to join before the first generation (--wait-workers)",
               wanted);
  int64_t logged_ms = NowMs();
  while (workers_.size() < wanted && !stop_.load()) {
    Poll(50);
    Tick();
    if (NowMs() - logged_ms >= 5000) {
      logged_ms = NowMs();
      spdlog::info("{} of {} workers joined; waiting (--wait-workers)", workers_.size(), wanted);
    }
  }
  if (!stop_.load()) spdlog::info("{} workers joined: starting", workers_.size());
}

void Coordinator::Poll(int timeout_ms) {
  socket_.Wait(timeout_ms);
  const auto t0 = Clock::now();
  Drain(1000);
  busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Coordinator::Drain(int max) {
  int n = 0;
  socket_.Drain(max, [this, &n](proto::RawMessage& m) {
    ++n;
    Handle(m);
    return true;
  });
  backlog_ = n >= max;
}

RunOutcome Coordinator::Run() {
  if (!Start()) return {.exit_code = 1};
  spdlog::info("coordinator of run {} listening on {}; run folder {}", socket_.run_id(),
               socket_.endpoint(), options_.server.run_dir);
  WaitForWorkers();
  while (!state_.finished() && !stop_.load() && !failed()) {
    StartGeneration();
    while (!scheduler_.done() && !stop_.load()) {
      Poll(5);
      const auto t0 = Clock::now();
      Tick();
      dispatch_.Serve(NowMs());
      busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    if (scheduler_.done()) {
      FinishGeneration();
    } else {
      record_.DropUnfinishedGeneration();  // stopped in mid-generation
    }
  }
  if (stop_.load() && !failed() && Checkpoint()) {
    spdlog::info("stopping at generation {}: checkpoint written, resume with --resume",
                 state_.generation());
  }
  if (failed()) {
    spdlog::error("{}", failure_.LastWords("run " + socket_.run_id(),
                                           "generation " + std::to_string(state_.generation()),
                                           options_.server.run_dir));
    socket_.LogAuthSummary();
    return {.exit_code = run::kExitWriteFailed};
  }
  // BYE only when the run is over: after a stop, workers wait for the resume.
  if (state_.finished()) {
    std::set<std::string> peers;
    for (const auto& [identity, w] : workers_) peers.insert(identity);
    SayFarewell(socket_, peers, 2 * options_.config.heartbeat_ms, "worker");
  }
  spdlog::info("run {} {} after generation {}; rejected messages: {}", socket_.run_id(),
               state_.finished() ? "finished" : "stopped", state_.generation(),
               socket_.rejects().Summary());
  socket_.LogAuthSummary();
  return {.exit_code = 0, .finished = state_.finished()};
}

}  // namespace

RunOutcome RunEsCoordinator(const CoordinatorOptions& options, const std::atomic<bool>& stop) {
  Coordinator c(options, stop);
  return c.Run();
}

}  // namespace strider::coordinator
