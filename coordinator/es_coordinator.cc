#include "coordinator/es_coordinator.h"

#include <atomic>
#include <chrono>
#include <optional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/clock.h"
#include "coordinator/es_report.h"
#include "coordinator/es_state.h"
#include "coordinator/es_verifier.h"
#include "coordinator/peer_table.h"
#include "coordinator/run_reporter.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "coordinator/unit_scheduler.h"
#include "coordinator/verified_units.h"
#include "proto/codec.h"
#include "proto/convert.h"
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
        verifier_({options_, scheduler_, state_, socket_, workers_, totals_}) {}

  RunOutcome Run();

 private:
  bool Start();
  void StartGeneration();
  void Poll(int timeout_ms);
  void Handle(proto::RawMessage& m);
  void HandleResult(const std::string& identity, const wire::UnitResult& r);
  void Tick();
  void ServeWaiting();
  void SendUnit(const std::string& identity, EsWorker& w, const UnitSpec& unit);
  void Miss(const std::string& identity, const char* why);
  void JudgeSlackers();
  void FinishGeneration();
  bool Checkpoint();
  wire::EsCheckpoint MakeCheckpoint() const;
  // A file write failed: the run stops with it (exit code kExitWriteFailed).
  void Fail(const std::string& what, const Status& s) { Fail(s.Context(what)); }
  void Fail(const Status& s);  // s names the write
  bool failed() const { return !failure_.empty(); }
  void SaveBest(const GenerationStats& s);
  void Reject(proto::Reject kind, const std::string& identity, const std::string& why) {
    socket_.Reject(kind, identity, why);
  }
  void SendTo(const std::string& identity, wire::Kind kind,
              const google::protobuf::MessageLite& body);
  int AliveWorkers() const { return static_cast<int>(workers_.size()); }

  CoordinatorOptions options_;
  const std::atomic<bool>& stop_;  // set by the caller: checkpoint and stop
  EsState state_;
  UnitScheduler scheduler_;
  ServerSocket socket_;
  // A hoarder cut off gets nothing back by going silent and saying HELLO again.
  PeerTable<EsWorker> workers_;
  // Whether ServeWaiting has anything to do: set by what can free or want
  // work (any message but a heartbeat, a new generation, units taken back),
  // and every 50 ms in any case; with a thousand idle peers connected, the
  // loop does not walk them all on every heartbeat.
  bool serve_ = true;
  int64_t served_ms_ = 0;

  EsTotals totals_;            // steps and episodes (checkpointed), late results
  double elapsed_before_ = 0;  // seconds from earlier sessions of this run
  double best_eval_ = -1e300;

  Clock::time_point started_ = Clock::now();
  Clock::time_point generation_started_ = Clock::now();
  uint64_t generation_bytes_in0_ = 0, generation_bytes_out0_ = 0;  // the totals at its start
  uint64_t logged_misses_ = 0;
  std::vector<float> evaluated_params_;    // of the generation being evaluated,
  common::ObsStats evaluated_obs_totals_;  // kept in case it is a new best
  double busy_seconds_ = 0;                // coordinator work this generation (outside poll waits)
  std::optional<RunReporter> reporter_;
  std::string failure_;                 // the write that failed and stopped the run; empty: none
  std::optional<uint64_t> last_saved_;  // the generation of the last checkpoint written
  EsVerifier verifier_;                 // verified units, the referee, liars
};

void Coordinator::SendTo(const std::string& identity, wire::Kind kind,
                         const google::protobuf::MessageLite& body) {
  socket_.Send(identity, kind, body);
  workers_.Sent(identity, NowMs());
}

bool Coordinator::Start() {
  const auto& c = options_.config;
  if (options_.resume) {
    std::string from;
    auto ckpt = LoadResumePoint(
        options_.run_dir, "gen-", options_.fall_back, run::ParseCheckpoint,
        [](const std::string& path) { return run::LoadCheckpoint(path); }, &from);
    if (!ckpt.ok()) return CannotStart(ckpt.status());
    auto config = proto::FromWire(ckpt->config());
    if (!config.ok()) {
      spdlog::error("cannot resume: the checkpoint's {}", config.status().message());
      return false;
    }
    state_ = EsState(*config);
    options_.config = *config;
    if (Status err = state_.RestoreFrom(*ckpt); !err.ok()) {
      spdlog::error("cannot resume: {}", err.message());
      return false;
    }
    socket_.set_run_id(ckpt->run_id());
    totals_.env_steps = ckpt->env_steps();
    totals_.episodes = ckpt->episodes();
    elapsed_before_ = ckpt->elapsed_seconds();
    best_eval_ = ckpt->best_eval_return();
    socket_.RestoreTraffic(ckpt->wire_bytes_in(), ckpt->wire_bytes_out());
    if (Status s = run::TruncateMetrics(options_.run_dir, state_.generation()); !s.ok()) {
      spdlog::error("cannot resume: {}", s.message());
      return false;
    }
    spdlog::info("resumed run {} at generation {} from {}", socket_.run_id(), state_.generation(),
                 from);
  } else {
    if (Status s = ValidateEsConfig(c); !s.ok()) {
      spdlog::error("{}", s.message());
      return false;
    }
    socket_.set_run_id(run::NewRunId());
    if (!options_.init_from.empty()) {
      bool checksummed = true;
      auto init = run::LoadCheckpoint(options_.init_from, &checksummed);
      if (!init.ok()) {
        spdlog::error("cannot warm-start: {}", init.status().message());
        return false;
      }
      if (!checksummed) {
        spdlog::warn("{} has no checksum (written by an older strider): it cannot be checked",
                     options_.init_from);
      }
      if (Status err = state_.WarmStartFrom(*init); !err.ok()) {
        spdlog::error("cannot warm-start from {}: {}", options_.init_from, err.message());
        return false;
      }
      spdlog::info("warm start from {}", options_.init_from);
    }
  }
  if (options_.config.verify > 0 && !options_.referee) {
    spdlog::error(
        "config: verify = {} needs the coordinator's own evaluator, which this program "
        "does not give it; run `strider coordinator` or `strider train`",
        options_.config.verify);
    return false;
  }
  OpenRunOptions open{.bind = {options_.bind, options_.curve, options_.insecure,
                               options_.config.heartbeat_ms, "worker"},
                      .run_dir = options_.run_dir,
                      .quiet = options_.quiet,
                      .first_checkpoint = {},
                      .on_listening = options_.on_listening};
  if (!options_.resume) open.first_checkpoint = [this] { return Checkpoint(); };  // generation 0
  return OpenRun(open, &socket_, &reporter_);
}

void Coordinator::StartGeneration() {
  scheduler_.StartGeneration(state_.generation(), state_.MakeUnits());
  verifier_.StartGeneration();
  serve_ = true;
  generation_started_ = Clock::now();
  generation_bytes_in0_ = socket_.bytes_in();
  generation_bytes_out0_ = socket_.bytes_out();
  busy_seconds_ = 0;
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
  if (h.kind() != wire::HEARTBEAT) serve_ = true;  // anything else may free or want work
  switch (h.kind()) {
    case wire::HEARTBEAT:
      return;
    case wire::WORK_REQUEST:
      if (w->wants < 1024) ++w->wants;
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
    ++totals_.late_backup_results;  // the slower copy of a backed-up unit: expected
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
      ++totals_.late_backup_results;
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

// A peer held work and did not answer: it is given less, then nothing.
void Coordinator::Miss(const std::string& identity, const char* why) {
  bool cut = false;
  EsWorker* p = workers_.Miss(identity, &cut);
  if (p == nullptr) return;  // gone meanwhile: counted on the record it would come back to
  const EsWorker& w = *p;
  // The first few, then every 100th: a thousand hoarders must not flood the log.
  if (++logged_misses_ <= 5 || logged_misses_ % 100 == 0) {
    spdlog::warn("worker {}{}{} {}: {} ({} miss(es) so far)", w.name, w.key.empty() ? "" : " key ",
                 w.key, why,
                 cut ? "no more work for it" : "room cut to " + std::to_string(w.standing.room()),
                 workers_.departed().misses());
  }
}

void Coordinator::JudgeSlackers() {
  for (const std::string& identity : scheduler_.Slackers()) {
    Miss(identity, "took units and returned nothing while the others did the generation");
  }
}

void Coordinator::Tick() {
  const int64_t now = NowMs();
  const int64_t hb = options_.config.heartbeat_ms;
  workers_.Tick(
      now, hb,
      [&](const std::string& identity, const EsWorker& w, int64_t silent_ms) {
        const int n = scheduler_.ReleaseWorker(identity);
        spdlog::warn("worker {} is silent for {} ms: presumed dead, {} unit(s) reassigned", w.name,
                     silent_ms, n);
        serve_ = true;
      },
      [&](const std::string& identity) { SendTo(identity, wire::HEARTBEAT, wire::Heartbeat{}); });
  std::vector<std::string> expired;
  if (const int n = scheduler_.ExpireLeases(now, &expired); n > 0) {
    serve_ = true;
    spdlog::warn("{} unit(s) past their lease of {} ms: reassigned", n, options_.config.lease_ms);
  }
  for (const std::string& identity : expired) Miss(identity, "let a lease run out");
  if (options_.config.verify > 0 && verifier_.Tick()) serve_ = true;  // a liar's units may be open
  socket_.LogAuthFailures(now);
}

// Every waiting peer that has room gets units, one per peer per round, trusted
// peers first; probation peers get pending units only, or, while no trusted
// peer is connected, copies of units no trusted peer holds (unit_scheduler.h).
void Coordinator::ServeWaiting() {
  const int64_t now = NowMs();
  if (!serve_ && now - served_ms_ < 50) return;
  serve_ = false;
  served_ms_ = now;
  const bool any_trusted = workers_.AnyTrusted();
  for (const bool trusted : {true, false}) {
    const Standing standing = trusted       ? Standing::kTrusted
                              : any_trusted ? Standing::kProbation
                                            : Standing::kProbationAlone;
    std::vector<std::pair<const std::string*, EsWorker*>> waiting;
    for (auto& [identity, w] : workers_) {
      if (w.wants > 0 && w.standing.room() > 0 && w.standing.trusted() == trusted) {
        waiting.emplace_back(&identity, &w);
      }
    }
    while (!waiting.empty()) {
      size_t kept = 0;
      for (auto& [identity, w] : waiting) {
        if (w->wants == 0 || scheduler_.Held(*identity) >= w->standing.room()) continue;
        const UnitSpec* unit =
            scheduler_.Assign(*identity, NowMs(), options_.config.lease_ms, standing);
        if (unit == nullptr) continue;
        SendUnit(*identity, *w, *unit);
        waiting[kept++] = {identity, w};
      }
      waiting.resize(kept);
    }
  }
}

void Coordinator::SendUnit(const std::string& identity, EsWorker& w, const UnitSpec& unit) {
  wire::WorkUnit msg;
  msg.set_generation(scheduler_.generation());
  msg.set_unit_id(unit.id);
  msg.set_kind(unit.kind == UnitKindTag::kTrain ? wire::TRAIN : wire::EVAL);
  msg.mutable_items()->Assign(unit.items.begin(), unit.items.end());
  if (w.generation_sent != static_cast<int64_t>(scheduler_.generation())) {
    state_.FillGenerationData(msg.mutable_data());
    w.generation_sent = static_cast<int64_t>(scheduler_.generation());
  }
  --w.wants;
  SendTo(identity, wire::WORK_UNIT, msg);
}

wire::EsCheckpoint Coordinator::MakeCheckpoint() const {
  wire::EsCheckpoint c;
  c.set_format_version(run::kCheckpointFormat);
  c.set_run_id(socket_.run_id());
  state_.SaveTo(&c);
  c.set_env_steps(totals_.env_steps);
  c.set_episodes(totals_.episodes);
  c.set_elapsed_seconds(elapsed_before_ +
                        std::chrono::duration<double>(Clock::now() - started_).count());
  c.set_best_eval_return(best_eval_);
  c.set_wire_bytes_in(socket_.bytes_in());
  c.set_wire_bytes_out(socket_.bytes_out());
  return c;
}

bool Coordinator::Checkpoint() {
  if (Status s = run::SaveCheckpoint(options_.run_dir, MakeCheckpoint()); !s.ok()) {
    Fail("checkpoint of generation " + std::to_string(state_.generation()), s);
    return false;
  }
  last_saved_ = state_.generation();
  return true;
}

void Coordinator::Fail(const Status& s) {
  if (failed()) return;
  failure_ = s.message();
  spdlog::error("writing the {} failed; the run stops", failure_);
}

// The parameters that were just evaluated (those of the finished generation)
// with the statistics they were evaluated under, as checkpoints/best.pb.
void Coordinator::SaveBest(const GenerationStats& s) {
  wire::EsCheckpoint c = MakeCheckpoint();
  c.set_generation(s.generation);
  c.mutable_params()->Assign(evaluated_params_.begin(), evaluated_params_.end());
  proto::ToWire(evaluated_obs_totals_, c.mutable_obs_totals());
  const std::string path = options_.run_dir + "/checkpoints/best.pb";
  if (Status st = run::WriteCheckpointFile(path, c); !st.ok()) Fail("best checkpoint", st);
}

void Coordinator::FinishGeneration() {
  JudgeSlackers();
  if (state_.evaluates_this_generation()) {  // kept in case the evaluation is a new best
    evaluated_params_ = state_.params();
    evaluated_obs_totals_ = state_.obs_totals();
  }
  const auto t0 = Clock::now();
  const GenerationStats s = state_.Update();
  busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  const double gen_seconds =
      std::chrono::duration<double>(Clock::now() - generation_started_).count();
  const double elapsed =
      elapsed_before_ + std::chrono::duration<double>(Clock::now() - started_).count();
  const double sps = static_cast<double>(s.train_steps + s.eval_steps) / gen_seconds;
  const bool new_best = s.eval_return && *s.eval_return > best_eval_;
  const uint64_t bytes_in = socket_.bytes_in() - generation_bytes_in0_;
  const uint64_t bytes_out = socket_.bytes_out() - generation_bytes_out0_;
  if (new_best) best_eval_ = *s.eval_return;

  const EsGenerationFigures f{.stats = s,
                              .env_steps_total = totals_.env_steps,
                              .steps_per_second = sps,
                              .workers = AliveWorkers(),
                              .units_reassigned = scheduler_.reassigned(),
                              .units_backed_up = scheduler_.backups(),
                              .late_backup_results = totals_.late_backup_results,
                              .bytes_in = bytes_in,
                              .bytes_out = bytes_out,
                              .generation_seconds = gen_seconds,
                              .coordinator_busy_seconds = busy_seconds_,
                              .elapsed_seconds = elapsed,
                              .rejected = socket_.RejectsJson(),
                              .auth = socket_.AuthJson(),
                              .peers = workers_.Json(),
                              .verify = verifier_.Json()};
  if (Status st = reporter_->Write(
          static_cast<int64_t>(s.generation), EsGenerationReport(options_.config, f),
          "of generation " + std::to_string(s.generation), EsGenerationLine(f));
      !st.ok()) {
    Fail(st);
  }
  if (!failed() &&
      (state_.generation() % static_cast<uint64_t>(options_.config.checkpoint_every) == 0 ||
       state_.finished())) {
    Checkpoint();
  }
  if (new_best && !failed()) SaveBest(s);
}

void Coordinator::Poll(int timeout_ms) {
  socket_.Wait(timeout_ms);
  const auto t0 = Clock::now();
  socket_.Drain(1000, [this](proto::RawMessage& m) {
    Handle(m);
    return true;
  });
  busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

RunOutcome Coordinator::Run() {
  if (!Start()) return {.exit_code = 1};
  spdlog::info("coordinator of run {} listening on {}; run folder {}", socket_.run_id(),
               socket_.endpoint(), options_.run_dir);
  while (!state_.finished() && !stop_.load() && !failed()) {
    StartGeneration();
    while (!scheduler_.done() && !stop_.load()) {
      Poll(5);
      Tick();
      ServeWaiting();
    }
    if (scheduler_.done()) FinishGeneration();
  }
  if (stop_.load() && !failed() && Checkpoint()) {
    spdlog::info("stopping at generation {}: checkpoint written, resume with --resume",
                 state_.generation());
  }
  if (failed()) {
    // What was saved before stays: the files are written atomically.
    spdlog::error(
        "run {} stopped at generation {}: writing the {}. Its last good checkpoint, {}/"
        "checkpoints/latest.pb{}, is unchanged: free space on the disk or make the run folder "
        "writable, then continue with --resume",
        socket_.run_id(), state_.generation(), failure_, options_.run_dir,
        last_saved_ ? " (generation " + std::to_string(*last_saved_) + ")" : "");
    socket_.LogAuthSummary();
    return {.exit_code = run::kExitWriteFailed};
  }
  // BYE only when the run is over: after a stop, workers wait for the resume.
  if (state_.finished()) {
    for (const auto& [identity, w] : workers_) SendTo(identity, wire::BYE, wire::Bye{});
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
