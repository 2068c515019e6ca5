#include "coordinator/a3c_server.h"

#include <atomic>
#include <chrono>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "coordinator/a3c_admission.h"
#include "coordinator/a3c_evaluations.h"
#include "coordinator/a3c_report.h"
#include "coordinator/a3c_run_record.h"
#include "coordinator/farewell.h"
#include "coordinator/param_server.h"
#include "coordinator/peer_table.h"
#include "coordinator/run_failure.h"
#include "coordinator/run_reporter.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "metrics/push_histograms.h"
#include "proto/a3c_messages.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/health_file.h"
#include "run/run_files.h"

namespace strider::coordinator {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kReportSeconds = 2.0;

using common::NowMs;

struct Learner : Peer {
  Learner(double push_rate, int64_t heartbeat_ms) : admission(push_rate, heartbeat_ms) {}
  uint64_t learner_id = 0;
  PushAdmission admission;  // which of its pulls and pushes are answered, and when
};

class Server {
 public:
  Server(const A3cServerOptions& o, const std::atomic<bool>& stop)
      : options_(o), stop_(stop), run_(o.config), evals_(o.evaluate) {}

  RunOutcome Run();

 private:
  bool Start();
  void Poll(int timeout_ms);
  void Handle(proto::RawMessage& m);
  void HandleHello(const std::string& identity, const wire::Hello& hello);
  void HandlePull(const std::string& identity, Learner& l);
  void HandlePush(const std::string& identity, Learner& l, const wire::A3cPush& push);
  void SendParams(const std::string& identity, uint64_t push_seq, bool applied);
  void Tick();
  void MaybeSnapshotForEvaluation();
  // An evaluation's result: its row, and best.pb if it is the best so far.
  void Evaluated(const A3cEvalSnapshot& s, const A3cEvalResult& r);
  void Report();
  bool Checkpoint();
  bool failed() const { return failure_.failed(); }
  void Reject(proto::Reject kind, const std::string& identity, const std::string& why,
              bool fatal = false) {
    socket_.Reject(kind, identity, why, fatal);
  }
  void SendTo(const std::string& identity, wire::Kind kind,
              const google::protobuf::MessageLite& body);
  void StartInterval() { interval_ = {.start = socket_.Mark()}; }
  // The report's row, scalars and line at `step` env steps (run_reporter.h).
  void Write(int64_t step, const RunReport& report, const std::string& line);

  A3cServerOptions options_;
  const std::atomic<bool>& stop_;                        // set by the caller: checkpoint and stop
  run::HealthFile health_{options_.server.health_file};  // beaten by every Tick
  A3cRunRecord run_;  // config, parameters, normaliser, counters (checkpointed)
  ServerSocket socket_;
  PeerTable<Learner> learners_;
  std::vector<double> gradient_;  // scratch for a push's gradient in double

  RecentReturns recent_returns_;
  Clock::time_point last_checkpoint_ = Clock::now();
  A3cInterval interval_;
  A3cEvaluations evals_;  // its next mark is checkpointed
  std::optional<RunReporter> reporter_;
  RunFailure failure_;  // the write that failed and stopped the run, the last checkpoint
  std::optional<metrics::PushHistograms> push_metrics_;  // with --metrics-listen
};

void Server::SendTo(const std::string& identity, wire::Kind kind,
                    const google::protobuf::MessageLite& body) {
  socket_.Send(identity, kind, body);
  learners_.Sent(identity, NowMs());
}

bool Server::Start() {
  const Status started = options_.server.resume
                             ? ResumeA3cRun(options_.server.run_dir, options_.server.fall_back,
                                            &run_, &evals_, &socket_)
                             : StartA3cRun(options_.server.init_from, &run_, &socket_);
  if (!started.ok()) return CannotStart(started);
  const auto initial_state = [this] { return Checkpoint(); };
  if (!OpenRun(
          OpenRunOptionsOf(options_.server, run_.config.heartbeat_ms, "learner", initial_state),
          &socket_, &reporter_)) {
    return false;
  }
  gradient_.resize(static_cast<size_t>(run_.model.num_params()));
  if (options_.server.metrics)
    push_metrics_ = metrics::PushHistograms::Register(options_.server.metrics->registry());
  StartInterval();
  return true;
}

void Server::Handle(proto::RawMessage& m) {
  wire::Header h;
  if (!socket_.DecodeHeader(m, &h)) return;
  if (h.kind() == wire::HELLO) {
    wire::Hello hello;
    if (!socket_.DecodeBody(m, &hello)) return;
    return HandleHello(m.identity, hello);
  }
  Learner* l = learners_.Find(m.identity);
  if (l == nullptr) {
    return Reject(proto::Reject::kUnexpected, m.identity,
                  "message from an unregistered peer; send HELLO first");
  }
  learners_.Seen(*l, NowMs());
  switch (h.kind()) {
    case wire::HEARTBEAT:
      return;
    case wire::A3C_PULL:
      return HandlePull(m.identity, *l);
    case wire::A3C_PUSH: {
      wire::A3cPush push;
      if (!socket_.DecodeBody(m, &push)) return;
      return HandlePush(m.identity, *l, push);
    }
    case wire::BYE:
      spdlog::info("learner {} left", l->name);
      run_.ps.ForgetWorker(m.identity);
      learners_.Depart(m.identity);
      return;
    default:
      return Reject(
          proto::Reject::kUnexpected, m.identity,
          "an A3C parameter server does not take messages of kind " + wire::Kind_Name(h.kind()));
  }
}

void Server::HandleHello(const std::string& identity, const wire::Hello& hello) {
  if (hello.algorithm() != wire::ALGO_A3C) {
    return Reject(proto::Reject::kUnexpected, identity,
                  "this coordinator runs A3C; start the worker with `strider worker --algo a3c`",
                  /*fatal=*/true);
  }
  if (learners_.Find(identity) == nullptr && socket_.RefuseIfFull(identity, learners_.size())) {
    return;
  }
  auto [l, inserted] = learners_.Join(identity, hello.worker_name().substr(0, 128), "", NowMs(),
                                      PushRate(run_.config), run_.config.heartbeat_ms);
  if (inserted) {
    l.learner_id = run_.counters.next_learner_id++;
  } else {
    run_.ps.ForgetWorker(identity);  // registering again restarts its push numbers
  }
  l.admission.Registered();  // it pulls first
  spdlog::info("learner {} joined as learner {} ({} connected)", l.name, l.learner_id,
               learners_.size());
  wire::Welcome welcome;
  welcome.set_run_id(socket_.run_id());
  proto::ToWire(run_.config, welcome.mutable_a3c_config());
  welcome.set_learner_id(l.learner_id);
  SendTo(identity, wire::WELCOME, welcome);
}

void Server::SendParams(const std::string& identity, uint64_t push_seq, bool applied) {
  wire::A3cParams p = run_.Params();
  p.set_push_seq(push_seq);
  p.set_applied(applied);
  SendTo(identity, wire::A3C_PARAMS, p);
  if (Learner* l = learners_.Find(identity)) l->admission.Sent(run_.ps.version(), NowMs());
}

void Server::HandlePull(const std::string& identity, Learner& l) {
  if (!l.admission.Pull(NowMs())) {
    return Reject(
        proto::Reject::kRateLimited, identity,
        "pull from " + l.name + " while it holds fresh parameters, or too often: answered later");
  }
  SendParams(identity, 0, false);
}

// A push is checked in this order: its contents (ValidateA3cPush) and the
// parameter server's rules (finite, no future version, a new sequence
// number), without applying it; then the learner's admission (a3c_admission.h:
// the answer to the parameters last sent to it, within its rate). A refused
// push is answered with the current parameters only when the learner may
// have them, so an honest learner goes on and a flood of pushes gets no flood
// of answers.
void Server::HandlePush(const std::string& identity, Learner& l, const wire::A3cPush& push) {
  const Clock::time_point received = Clock::now();
  ++run_.counters.pushes_total;
  const int n = run_.model.num_params();
  const int64_t now = NowMs();
  const std::string which = "push " + std::to_string(push.push_seq()) + " from " + l.name + ": ";
  auto refuse = [&](proto::Reject kind, const std::string& why) {
    Reject(kind, identity, which + why);
    if (l.admission.AnswerRefused(now)) SendParams(identity, push.push_seq(), false);
  };
  auto stats = proto::ValidateA3cPush(run_.config, n, push);
  if (!stats.ok()) return refuse(proto::Reject::kInvalid, stats.status().message());
  for (int k = 0; k < n; ++k) gradient_[static_cast<size_t>(k)] = push.gradient(k);
  Push p{identity, push.push_seq(), push.version(), gradient_};
  if (Status s = run_.Check(p); !s.ok()) return refuse(s.code(), s.message());
  bool answer = false;
  if (Status s = l.admission.Push(push.push_seq(), push.version(), now, &answer); !s.ok()) {
    Reject(s.code(), identity, which + s.message());
    if (answer) SendParams(identity, push.push_seq(), false);
    return;
  }
  const uint64_t version = run_.ps.version();  // Check refused any push from the future
  const PushOutcome outcome = run_.Take(std::move(p), push, *stats);
  interval_.Count(push);
  recent_returns_.Add(push);
  MaybeSnapshotForEvaluation();
  SendParams(identity, push.push_seq(), outcome == PushOutcome::kApplied);
  if (push_metrics_) {
    push_metrics_->staleness->Observe(static_cast<double>(version - push.version()));
    push_metrics_->seconds->Observe(std::chrono::duration<double>(Clock::now() - received).count());
  }
}

void Server::Tick() {
  health_.Beat();
  const int64_t now = NowMs();
  const int64_t hb = run_.config.heartbeat_ms;
  learners_.Tick(
      now, hb,
      [&](const std::string& identity, const Learner& l, int64_t silent_ms) {
        spdlog::warn("learner {} is silent for {} ms: presumed dead", l.name, silent_ms);
        run_.ps.ForgetWorker(identity);
      },
      [&](const std::string& identity) { SendTo(identity, wire::HEARTBEAT, wire::Heartbeat{}); });
  for (auto& [identity, l] : learners_) {  // answers the rate held back, as it allows
    if (const auto seq = l.admission.Due(now)) SendParams(identity, *seq, false);
  }
  socket_.LogAuthFailures(now);
  evals_.Collect(false,
                 [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
  evals_.StartNext(run_.config, run_.model.policy_params());
  if (!failed() && interval_.start.seconds() >= kReportSeconds) Report();
  if (!failed() && std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
                       run_.config.checkpoint_every_s) {
    Checkpoint();
  }
}

void Server::MaybeSnapshotForEvaluation() {
  if (!evals_.Due(run_.counters.env_steps, run_.config.eval_every_steps)) return;
  evals_.Take(run_.Snapshot(recent_returns_.mean()), run_.config.eval_every_steps);
}

void Server::Evaluated(const A3cEvalSnapshot& s, const A3cEvalResult& r) {
  double& best = run_.counters.best_eval;
  Write(static_cast<int64_t>(s.env_steps), A3cEvalReport(s, r),
        A3cEvalLine(s, r, run_.config.eval_episodes, best));
  if (r.mean <= best) return;
  best = r.mean;
  const wire::A3cCheckpoint c = MakeA3cBestCheckpoint(run_, s, evals_, socket_);
  if (Status st = run::WriteCheckpointFile(options_.server.run_dir + "/checkpoints/best.pb", c);
      !st.ok()) {
    failure_.Fail("best checkpoint", st);
  }
}

void Server::Write(int64_t step, const RunReport& report, const std::string& line) {
  if (Status st = reporter_->Write(step, report, "at " + std::to_string(step) + " env steps", line);
      !st.ok()) {
    failure_.Fail(st);
  }
}

void Server::Report() {
  const A3cProgressFigures f{.run = run_,
                             .interval = interval_,
                             .seconds = interval_.start.seconds(),
                             .elapsed_seconds = run_.elapsed(),
                             .train_return = recent_returns_.mean(),
                             .workers = learners_.size(),
                             .bytes_in = socket_.bytes_in() - interval_.start.bytes_in,
                             .bytes_out = socket_.bytes_out() - interval_.start.bytes_out,
                             .rejected = socket_.RejectsJson(),
                             .auth = socket_.AuthJson(),
                             .last_eval = evals_.last_mean()};
  Write(static_cast<int64_t>(run_.counters.env_steps), A3cProgressReport(f), A3cProgressLine(f));
  StartInterval();
}

bool Server::Checkpoint() {
  last_checkpoint_ = Clock::now();
  return failure_.Checkpointed(
      std::to_string(run_.counters.env_steps) + " env steps",
      run::SaveA3cCheckpoint(options_.server.run_dir, MakeA3cCheckpoint(run_, evals_, socket_)));
}

void Server::Poll(int timeout_ms) {
  socket_.Wait(timeout_ms);
  socket_.Drain(1000, [this](proto::RawMessage& m) {
    Handle(m);
    return !run_.Done();
  });
}

RunOutcome Server::Run() {
  if (!Start()) return {.exit_code = 1};
  spdlog::info("A3C parameter server of run {} listening on {}; run folder {}; {} parameters",
               socket_.run_id(), socket_.endpoint(), options_.server.run_dir,
               run_.model.num_params());
  MaybeSnapshotForEvaluation();  // the initial parameters (new runs)
  while (!run_.Done() && !stop_.load() && !failed()) {
    Poll(5);
    Tick();
  }
  const bool finished = run_.Done() && !failed();
  if (finished) {
    // The run is over: learners leave, then the final evaluation.
    std::set<std::string> peers;
    for (const auto& [identity, l] : learners_) peers.insert(identity);
    SayFarewell(socket_, peers, 2 * run_.config.heartbeat_ms, "learner");
    Report();
    evals_.DueAtEnd(run_.counters.env_steps);  // a final evaluation of the final parameters
    MaybeSnapshotForEvaluation();
  }
  evals_.Finish(
      run_.config, run_.model.policy_params(), [this] { return failed(); },
      [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
  if (!failed() && Checkpoint() && !finished) {
    spdlog::info("stopping at {} env steps: checkpoint written, resume with --resume",
                 run_.counters.env_steps);
  }
  if (failed()) {
    spdlog::error("{}", failure_.LastWords("A3C run " + socket_.run_id(),
                                           std::to_string(run_.counters.env_steps) + " env steps",
                                           options_.server.run_dir));
    socket_.LogAuthSummary();
    return {.exit_code = run::kExitWriteFailed};
  }
  spdlog::info(
      "A3C run {} {} after {} env steps, {} pushes ({} applied, {} stale, {} duplicate, "
      "{} invalid); rejected messages: {}",
      socket_.run_id(), finished ? "finished" : "stopped", run_.counters.env_steps,
      run_.counters.pushes_total, run_.ps.count(PushOutcome::kApplied),
      run_.ps.count(PushOutcome::kDroppedStale), run_.ps.count(PushOutcome::kDuplicate),
      run_.ps.count(PushOutcome::kInvalid), socket_.rejects().Summary());
  socket_.LogAuthSummary();
  return {.exit_code = 0, .finished = finished};
}

}  // namespace

RunOutcome RunA3cServer(const A3cServerOptions& options, const std::atomic<bool>& stop) {
  Server s(options, stop);
  return s.Run();
}

}  // namespace strider::coordinator
