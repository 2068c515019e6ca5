#include "coordinator/a3c_server.h"

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "coordinator/a3c_admission.h"
#include "coordinator/a3c_evaluations.h"
#include "coordinator/a3c_report.h"
#include "coordinator/a3c_run_record.h"
#include "coordinator/param_server.h"
#include "coordinator/peer_server.h"
#include "metrics/push_histograms.h"
#include "proto/a3c_messages.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"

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

// The A3C part of the server: pulls, pushes, the report intervals,
// evaluations, periodic checkpoints; the rest is the peer-serving loop's
// (peer_server.h).
class Server : public PeerService<Learner> {
 public:
  Server(const A3cServerOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        server_(options_.server,
                {.server = "A3C parameter server",
                 .a_server = "an A3C parameter server",
                 .run = "A3C run",
                 .peer = "learner",
                 .checkpoint_when_finished = true},
                stop, *this),
        run_(o.config),
        evals_(o.evaluate) {}

  RunOutcome Run() { return server_.Run(); }

  Status StartNew(const std::string& init_from, ServerSocket* socket) override {
    return StartA3cRun(init_from, &run_, socket);
  }
  Status Resume(const std::string& run_dir, bool fall_back, ServerSocket* socket) override {
    return ResumeA3cRun(run_dir, fall_back, &run_, &evals_, socket, options_.resume_request);
  }
  int64_t heartbeat_ms() const override { return run_.config.heartbeat_ms; }
  std::string Position() const override {
    return std::to_string(run_.counters.env_steps) + " env steps";
  }
  Status SaveCheckpoint(const std::string& run_dir) override {
    last_checkpoint_ = Clock::now();
    return run::SaveA3cCheckpoint(run_dir, MakeA3cCheckpoint(run_, evals_, socket_));
  }
  void Serve() override;
  void Tick(int64_t now_ms) override;
  bool Done() const override { return run_.Done(); }
  void Finish(bool finished) override;
  std::string ListeningNote() const override {
    return "; " + std::to_string(run_.model.num_params()) + " parameters";
  }
  std::string ClosingNote() const override;

  Status Admit(const std::string& key, const wire::Hello& hello) override;
  Learner NewPeer() const override {
    return Learner(PushRate(run_.config), run_.config.heartbeat_ms);
  }
  void Joined(const std::string& identity, Learner& l, bool is_new,
              wire::Welcome* welcome) override;
  bool Handle(const proto::RawMessage& m, wire::Kind kind, Learner& l) override;
  void Left(const std::string& identity, Learner& /*l*/) override {
    run_.ps.ForgetWorker(identity);
  }
  void Dead(const std::string& identity, const Learner& l, int64_t silent_ms) override {
    spdlog::warn("learner {} is silent for {} ms: presumed dead", l.name, silent_ms);
    run_.ps.ForgetWorker(identity);
  }

 private:
  void HandlePull(const std::string& identity, Learner& l);
  void HandlePush(const std::string& identity, Learner& l, const wire::A3cPush& push);
  void SendParams(const std::string& identity, uint64_t push_seq, bool applied);
  void MaybeSnapshotForEvaluation();
  // An evaluation's result: its row, and best.pb if it is the best so far.
  void Evaluated(const A3cEvalSnapshot& s, const A3cEvalResult& r);
  void Report();
  void StartInterval() { interval_ = {.start = socket_.Mark()}; }
  // The report's row, scalars and line at `step` env steps (run_reporter.h).
  void Write(int64_t step, const RunReport& report, const std::string& line);

  A3cServerOptions options_;
  PeerServer<Learner> server_;
  ServerSocket& socket_ = server_.socket();
  PeerTable<Learner>& learners_ = server_.peers();
  A3cRunRecord run_;              // config, parameters, normaliser, counters (checkpointed)
  std::vector<double> gradient_;  // scratch for a push's gradient in double

  RecentReturns recent_returns_;
  Clock::time_point last_checkpoint_ = Clock::now();
  A3cInterval interval_;
  A3cEvaluations evals_;                                 // its next mark is checkpointed
  std::optional<metrics::PushHistograms> push_metrics_;  // with --metrics-listen
};

Status Server::Admit(const std::string& /*key*/, const wire::Hello& hello) {
  if (hello.algorithm() != wire::ALGO_A3C) {
    return proto::Rejected(
        proto::Reject::kUnexpected,
        "this coordinator runs A3C; start the worker with `strider worker --algo a3c`");
  }
  return Status::Ok();
}

void Server::Joined(const std::string& identity, Learner& l, bool is_new, wire::Welcome* welcome) {
  if (is_new) {
    l.learner_id = run_.counters.next_learner_id++;
  } else {
    run_.ps.ForgetWorker(identity);  // registering again restarts its push numbers
  }
  l.admission.Registered();  // it pulls first
  spdlog::info("learner {} joined as learner {} ({} connected)", l.name, l.learner_id,
               learners_.size());
  proto::ToWire(run_.config, welcome->mutable_a3c_config());
  welcome->set_learner_id(l.learner_id);
}

bool Server::Handle(const proto::RawMessage& m, wire::Kind kind, Learner& l) {
  if (kind == wire::A3C_PULL) {
    HandlePull(m.identity, l);
    return true;
  }
  if (kind != wire::A3C_PUSH) return false;
  wire::A3cPush push;
  if (socket_.DecodeBody(m, &push)) HandlePush(m.identity, l, push);
  return true;
}

void Server::SendParams(const std::string& identity, uint64_t push_seq, bool applied) {
  wire::A3cParams p = run_.Params();
  p.set_push_seq(push_seq);
  p.set_applied(applied);
  server_.Send(identity, wire::A3C_PARAMS, p);
  if (Learner* l = learners_.Find(identity)) l->admission.Sent(run_.ps.version(), NowMs());
}

void Server::HandlePull(const std::string& identity, Learner& l) {
  if (!l.admission.Pull(NowMs())) {
    return socket_.Reject(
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
    socket_.Reject(kind, identity, which + why);
    if (l.admission.AnswerRefused(now)) SendParams(identity, push.push_seq(), false);
  };
  auto stats = proto::ValidateA3cPush(run_.config, n, push);
  if (!stats.ok()) return refuse(proto::Reject::kInvalid, stats.status().message());
  for (int k = 0; k < n; ++k) gradient_[static_cast<size_t>(k)] = push.gradient(k);
  Push p{identity, push.push_seq(), push.version(), gradient_};
  if (Status s = run_.Check(p); !s.ok()) return refuse(proto::RejectOf(s), s.message());
  bool answer = false;
  if (Status s = l.admission.Push(push.push_seq(), push.version(), now, &answer); !s.ok()) {
    socket_.Reject(proto::RejectOf(s), identity, which + s.message());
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
    push_metrics_->seconds->Observe(common::SecondsSince(received));
  }
}

void Server::Tick(int64_t now_ms) {
  for (auto& [identity, l] : learners_) {  // answers the rate held back, as it allows
    if (const auto seq = l.admission.Due(now_ms)) SendParams(identity, *seq, false);
  }
  evals_.Collect(false,
                 [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
  evals_.StartNext(run_.config, run_.model.policy_params());
  if (!server_.failed() && interval_.start.seconds() >= kReportSeconds) Report();
  if (!server_.failed() &&
      common::SecondsSince(last_checkpoint_) >= run_.config.checkpoint_every_s) {
    server_.Checkpoint();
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
  server_.SaveBest(MakeA3cBestCheckpoint(run_, s, evals_, socket_));
}

void Server::Write(int64_t step, const RunReport& report, const std::string& line) {
  server_.Write(step, report, "at " + std::to_string(step) + " env steps", line);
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

void Server::Serve() {
  gradient_.resize(static_cast<size_t>(run_.model.num_params()));
  if (options_.server.metrics) {
    push_metrics_ = metrics::PushHistograms::Register(options_.server.metrics->registry());
  }
  StartInterval();
  MaybeSnapshotForEvaluation();  // the initial parameters (new runs)
  while (!run_.Done() && !server_.stopped() && !server_.failed()) {
    server_.Poll(5);
    server_.Tick();
  }
}

void Server::Finish(bool finished) {
  if (finished) {  // the learners have left: the last row, then the final evaluation
    Report();
    evals_.DueAtEnd(run_.counters.env_steps);  // a final evaluation of the final parameters
    MaybeSnapshotForEvaluation();
  }
  evals_.Finish(
      run_.config, run_.model.policy_params(), [this] { return server_.failed(); },
      [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
}

std::string Server::ClosingNote() const {
  const ParamServer& ps = run_.ps;
  return ", " + std::to_string(run_.counters.pushes_total) + " pushes (" +
         std::to_string(ps.count(PushOutcome::kApplied)) + " applied, " +
         std::to_string(ps.count(PushOutcome::kDroppedStale)) + " stale, " +
         std::to_string(ps.count(PushOutcome::kDuplicate)) + " duplicate, " +
         std::to_string(ps.count(PushOutcome::kInvalid)) + " invalid)";
}

}  // namespace

RunOutcome RunA3cServer(const A3cServerOptions& options, const std::atomic<bool>& stop) {
  Server s(options, stop);
  return s.Run();
}

}  // namespace strider::coordinator
