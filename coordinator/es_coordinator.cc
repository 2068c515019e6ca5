#include "coordinator/es_coordinator.h"

#include <atomic>
#include <chrono>
#include <string>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "coordinator/es_dispatch.h"
#include "coordinator/es_report.h"
#include "coordinator/es_run_record.h"
#include "coordinator/es_state.h"
#include "coordinator/es_verifier.h"
#include "coordinator/peer_server.h"
#include "proto/convert.h"
#include "run/run_files.h"

namespace strider::coordinator {
namespace {

using Clock = std::chrono::steady_clock;
using common::NowMs;
using common::SecondsSince;

// The ES part of the server: generations of units, their results, the
// update; the rest is the peer-serving loop's (peer_server.h).
class Coordinator : public PeerService<EsWorker> {
 public:
  Coordinator(const CoordinatorOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        server_(
            options_.server,
            {.server = "coordinator", .a_server = "a coordinator", .run = "run", .peer = "worker"},
            stop, *this),
        state_(o.config),
        dispatch_(
            {options_, scheduler_, state_, workers_,
             [this](const std::string& identity, const wire::WorkUnit& unit, zmq::message_t* data) {
               server_.Send(identity, wire::WORK_UNIT, unit, data);
             }}),
        verifier_({options_, scheduler_, state_, socket_, workers_, record_.totals}) {}

  RunOutcome Run() { return server_.Run(); }

  Status StartNew(const std::string& init_from, ServerSocket* socket) override {
    return Started(StartEsRun(init_from, &state_, socket));
  }
  Status Resume(const std::string& run_dir, bool fall_back, ServerSocket* socket) override {
    return Started(
        ResumeEsRun(run_dir, fall_back, &state_, &record_, socket, options_.resume_request));
  }
  int64_t heartbeat_ms() const override { return options_.config.heartbeat_ms; }
  std::string Position() const override {
    return "generation " + std::to_string(state_.generation());
  }
  Status SaveCheckpoint(const std::string& run_dir) override {
    return run::SaveCheckpoint(run_dir, MakeEsCheckpoint(state_, record_, socket_));
  }
  void Serve() override;
  void Tick(int64_t now_ms) override;
  bool Done() const override { return state_.finished(); }

  Status Admit(const std::string& key, const wire::Hello& hello) override {
    if (!key.empty() && verifier_.Banned(key)) {
      return proto::Rejected(
          proto::Reject::kUnexpected,
          "key " + key + " returned false results in this run and gets no more work");
    }
    if (hello.algorithm() != wire::ALGO_ES) {
      return proto::Rejected(proto::Reject::kUnexpected,
                             "this coordinator runs ES; start the worker without --algo a3c");
    }
    return Status::Ok();
  }
  EsWorker NewPeer() const override { return {}; }
  void Joined(const std::string& /*identity*/, EsWorker& w, bool /*is_new*/,
              wire::Welcome* welcome) override {
    w.generation_sent = -1;
    w.wants = 0;
    spdlog::info("worker {} joined ({} connected)", w.name, workers_.size());
    proto::ToWire(options_.config, welcome->mutable_config());
  }
  bool Handle(const proto::RawMessage& m, wire::Kind kind, EsWorker& w) override;
  void Left(const std::string& identity, EsWorker& /*w*/) override {
    scheduler_.ReleaseWorker(identity);
    dispatch_.Wake();
  }
  void Dead(const std::string& identity, const EsWorker& w, int64_t silent_ms) override {
    const int n = scheduler_.ReleaseWorker(identity);
    spdlog::warn("worker {} is silent for {} ms: presumed dead, {} unit(s) reassigned", w.name,
                 silent_ms, n);
    dispatch_.Wake();
  }

 private:
  // The run's state is set (new or resumed): its config is the coordinator's.
  Status Started(const Status& started);
  void StartGeneration();
  void HandleResult(const std::string& identity, EsWorker& w, const wire::UnitResult& r);
  void FinishGeneration();

  CoordinatorOptions options_;  // config: the checkpoint's, on resume
  PeerServer<EsWorker> server_;
  ServerSocket& socket_ = server_.socket();
  PeerTable<EsWorker>& workers_ = server_.peers();
  EsState state_;
  UnitScheduler scheduler_;
  EsRunRecord record_;  // steps, episodes, seconds, best evaluation (checkpointed)
  EsDispatch dispatch_;

  TrafficMark generation_start_;  // when the generation started, and the traffic then
  // Coordinator work this generation, outside poll waits: handling messages,
  // the tick and the dispatch, the update.
  double busy_seconds_ = 0;
  double cpu_at_start_ = 0;  // the loop thread's CPU time when the generation started
  EsVerifier verifier_;      // verified units, the referee, liars
};

Status Coordinator::Started(const Status& started) {
  if (!started.ok()) return started;
  options_.config = state_.config();  // the checkpoint's, on resume
  if (options_.config.verify > 0 && !options_.referee) {
    return Status::InvalidArgument(
        fmt::format("config: verify = {} needs the coordinator's own evaluator, which this program "
                    "does not give it; run `strider coordinator` or `strider train`",
                    options_.config.verify));
  }
  return Status::Ok();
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

bool Coordinator::Handle(const proto::RawMessage& m, wire::Kind kind, EsWorker& w) {
  dispatch_.Wake();  // anything but a heartbeat may free or want work
  if (kind == wire::WORK_REQUEST) {
    if (w.wants < 1024) ++w.wants;
    dispatch_.Asked(m.identity);
    return true;
  }
  if (kind != wire::UNIT_RESULT) return false;
  wire::UnitResult r;
  if (socket_.DecodeBody(m, &r)) HandleResult(m.identity, w, r);
  return true;
}

// A result is looked up in the scheduler once (Check), checked and converted
// by the state once (CheckResult), then applied: stored, or handed to
// verification.
void Coordinator::HandleResult(const std::string& identity, EsWorker& w,
                               const wire::UnitResult& r) {
  if (scheduler_.BackedUpInPreviousGeneration(r.generation(), r.unit_id(), identity)) {
    ++record_.totals.late_backup_results;  // the slower copy of a backed-up unit: expected
    w.standing.Alive();
    return;
  }
  const Completion found = scheduler_.Check(r.generation(), r.unit_id(), identity);
  switch (found) {
    case Completion::kStale:
      return socket_.Reject(proto::Reject::kStale, identity,
                            "result for generation " + std::to_string(r.generation()) +
                                ", now at " + std::to_string(scheduler_.generation()));
    case Completion::kUnknownUnit:
      return socket_.Reject(proto::Reject::kInvalid, identity,
                            "unit id " + std::to_string(r.unit_id()) + " does not exist");
    case Completion::kNotHolder:
      return socket_.Reject(proto::Reject::kNotLeased, identity,
                            "result for unit " + std::to_string(r.unit_id()) + " from " + w.name +
                                ", which was not given it");
    case Completion::kAccepted:
    case Completion::kDuplicate:
    case Completion::kBackupDuplicate:
      break;
  }
  const UnitSpec& unit = scheduler_.unit(r.unit_id());
  auto checked = state_.CheckResult(unit, r);
  if (!checked.ok())
    return socket_.Reject(proto::Reject::kInvalid, identity, checked.status().message());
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
      return socket_.Reject(proto::Reject::kDuplicate, identity,
                            "unit " + std::to_string(r.unit_id()) + " is already complete");
  }
  w.standing.Accepted();
  verifier_.Store(unit, *checked, identity);
}

void Coordinator::Tick(int64_t now_ms) {
  dispatch_.ExpireLeases(now_ms);
  // Verification may have settled a unit, and a liar's units may be open again.
  if (options_.config.verify > 0 && verifier_.Tick()) dispatch_.Wake();
}

void Coordinator::FinishGeneration() {
  dispatch_.JudgeSlackers();
  record_.KeepEvaluated(state_);  // in case the evaluation is a new best
  const auto t0 = Clock::now();
  const GenerationStats s = state_.Update();
  busy_seconds_ += SecondsSince(t0);
  const double gen_seconds = generation_start_.seconds();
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
                              .elapsed_seconds = record_.elapsed(),
                              .rejected = socket_.RejectsJson(),
                              .auth = socket_.AuthJson(),
                              .peers = workers_.Json(),
                              .verify = verifier_.Json()};
  server_.Write(static_cast<int64_t>(s.generation), EsGenerationReport(options_.config, f),
                "of generation " + std::to_string(s.generation), EsGenerationLine(f));
  if (!server_.failed() &&
      (state_.generation() % static_cast<uint64_t>(options_.config.checkpoint_every) == 0 ||
       state_.finished())) {
    server_.Checkpoint();
  }
  // best.pb: the parameters just evaluated, with the statistics they were evaluated under.
  if (new_best && !server_.failed()) {
    server_.SaveBest(MakeEsBestCheckpoint(state_, record_, socket_, s.generation));
  }
}

void Coordinator::Serve() {
  // --wait-workers N: no generation starts before N workers have joined.
  busy_seconds_ += server_.WaitForPeers(static_cast<size_t>(std::max(0, options_.wait_workers)),
                                        "--wait-workers");
  while (!state_.finished() && !server_.stopped() && !server_.failed()) {
    StartGeneration();
    while (!scheduler_.done() && !server_.stopped()) {
      busy_seconds_ += server_.Poll(5);
      const auto t0 = Clock::now();
      server_.Tick();
      dispatch_.Serve(NowMs());
      busy_seconds_ += SecondsSince(t0);
    }
    if (scheduler_.done()) {
      FinishGeneration();
    } else {
      record_.DropUnfinishedGeneration();  // stopped in mid-generation
    }
  }
}

}  // namespace

RunOutcome RunEsCoordinator(const CoordinatorOptions& options, const std::atomic<bool>& stop) {
  Coordinator c(options, stop);
  return c.Run();
}

}  // namespace strider::coordinator
