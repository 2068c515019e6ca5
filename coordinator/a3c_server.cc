#include "coordinator/a3c_server.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/a3c_shape.h"
#include "common/clock.h"
#include "common/normalizer.h"
#include "common/policy_network.h"
#include "coordinator/a3c_evaluations.h"
#include "coordinator/param_server.h"
#include "coordinator/peer_table.h"
#include "coordinator/run_reporter.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "coordinator/token_bucket.h"
#include "proto/a3c_messages.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/run_files.h"

namespace strider::coordinator {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kObs = common::kPolicyObsSize;
constexpr double kReportSeconds = 2.0;
constexpr size_t kReturnWindow = 100;  // training episodes in the running mean

using common::NowMs;

// Env steps a second that no learner thread can exceed (one walker steps at
// about 26,000 a second on this project's machines): what bounds a learner's
// pushes a second (PushRate).
constexpr double kMaxLearnerStepsPerSecond = 200000;

// Pushes a second a learner may make: no honest one gets near it.
double PushRate(const common::A3cConfig& c) {
  return kMaxLearnerStepsPerSecond / (static_cast<double>(c.envs_per_learner) * c.n_steps);
}

struct Learner : Peer {
  explicit Learner(double push_rate) : rate(push_rate, std::max(4.0, push_rate)) {}
  uint64_t learner_id = 0;
  uint64_t pushes = 0;
  // The version of the parameters last sent to it, until it pushes: a push is
  // taken only as the answer to them (one in flight, computed on them).
  std::optional<uint64_t> sent_version;
  int64_t params_sent_ms = 0;
  // An answer held back by the rate limit (the push's sequence number, 0 for
  // a pull), sent by Tick from deferred_until_ms on, as the rate allows.
  std::optional<uint64_t> deferred_answer;
  int64_t deferred_until_ms = 0;
  TokenBucket rate;  // its pushes and pulls
};

// Sums over one report interval.
struct Interval {
  uint64_t steps = 0, pushes = 0;
  uint64_t bytes_in0 = 0, bytes_out0 = 0;  // the socket's totals at its start
  double policy_loss = 0, value_loss = 0, entropy = 0;
  Clock::time_point start = Clock::now();
};

class Server {
 public:
  Server(const A3cServerOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        stop_(stop),
        config_(o.config),
        model_(common::A3cShape(o.config)),
        ps_(model_.InitParams(o.config.seed), RulesOf(o.config)),
        evals_(o.evaluate) {}

  RunOutcome Run();

 private:
  bool Start();
  Status WarmStart(const std::string& path);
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
  wire::A3cCheckpoint MakeCheckpoint() const;
  // A file write failed: the run stops with it (exit code kExitWriteFailed).
  void Fail(const std::string& what, const Status& s) { Fail(s.Context(what)); }
  void Fail(const Status& s);  // s names the write
  bool failed() const { return !failure_.empty(); }
  void Reject(proto::Reject kind, const std::string& identity, const std::string& why,
              bool fatal = false) {
    socket_.Reject(kind, identity, why, fatal);
  }
  void SendTo(const std::string& identity, wire::Kind kind,
              const google::protobuf::MessageLite& body);
  void StartInterval() {
    interval_ = Interval{};
    interval_.bytes_in0 = socket_.bytes_in();
    interval_.bytes_out0 = socket_.bytes_out();
  }
  double Elapsed() const {
    return elapsed_before_ + std::chrono::duration<double>(Clock::now() - started_).count();
  }
  double TrainReturn() const {
    if (recent_returns_.empty()) return 0;
    double s = 0;
    for (double r : recent_returns_) s += r;
    return s / static_cast<double>(recent_returns_.size());
  }
  double LrScale() const {
    if (!config_.lr_decay) return 1.0;
    return std::max(
        0.0, 1.0 - static_cast<double>(env_steps_) / static_cast<double>(config_.total_steps));
  }
  bool Done() const { return env_steps_ >= config_.total_steps; }
  // The report's row, scalars and line at `step` env steps (run_reporter.h).
  void Write(int64_t step, const RunReport& report, const std::string& line);

  A3cServerOptions options_;
  const std::atomic<bool>& stop_;  // set by the caller: checkpoint and stop
  common::A3cConfig config_;
  common::ActorCritic model_;
  ParamServer ps_;
  common::ObsStats obs_totals_{kObs};
  common::ObsNormalizer normalizer_{kObs};
  ServerSocket socket_;
  PeerTable<Learner> learners_;
  std::vector<double> gradient_;  // scratch for a push's gradient in double

  // Counters (checkpointed).
  uint64_t env_steps_ = 0, episodes_ = 0, pushes_total_ = 0;
  uint64_t next_learner_id_ = 0;
  double elapsed_before_ = 0, best_eval_ = -1e300;

  std::deque<double> recent_returns_;
  Clock::time_point started_ = Clock::now();
  Clock::time_point last_checkpoint_ = Clock::now();
  Interval interval_;
  A3cEvaluations evals_;  // its next mark is checkpointed
  std::optional<RunReporter> reporter_;
  std::string failure_;                 // the write that failed and stopped the run; empty: none
  std::optional<uint64_t> last_saved_;  // env steps of the last checkpoint written
};

void Server::SendTo(const std::string& identity, wire::Kind kind,
                    const google::protobuf::MessageLite& body) {
  socket_.Send(identity, kind, body);
  learners_.Sent(identity, NowMs());
}

Status Server::WarmStart(const std::string& path) {
  auto init = run::LoadA3cCheckpoint(path);
  if (!init.ok()) return init.status();
  // The same model keys give the same networks (A3cShape), so the
  // parameters fit; the description names every key that shapes them.
  const std::string theirs = common::DescribePolicy(common::PolicyConfigOf(init->config));
  const std::string ours = common::DescribePolicy(common::PolicyConfigOf(config_));
  if (theirs != ours) {
    return Status::Error("its policy is " + theirs + ", this run's " + ours +
                         "; warm-start from a run with the same model keys (history, policy, "
                         "lstm_size, hidden)");
  }
  const auto& p = init->message.params();
  ps_ = ParamServer({p.begin(), p.end()}, RulesOf(config_));
  obs_totals_ = init->obs_totals;
  normalizer_.Update(obs_totals_);
  return Status::Ok();
}

bool Server::Start() {
  if (options_.resume) {
    std::string from;
    auto ckpt = LoadResumePoint(options_.run_dir, "steps-", options_.fall_back,
                                run::ParseA3cCheckpoint, run::LoadA3cCheckpoint, &from);
    if (!ckpt.ok()) return CannotStart(ckpt.status());
    const wire::A3cCheckpoint& m = ckpt->message;
    config_ = ckpt->config;
    model_ = common::ActorCritic(common::A3cShape(config_));
    ps_ = ParamServer({m.params().begin(), m.params().end()}, RulesOf(config_));
    const std::vector<uint64_t> counts = {m.pushes_applied(), m.pushes_stale(),
                                          m.pushes_duplicate(), m.pushes_invalid()};
    if (Status s =
            ps_.Restore(m.version(), {m.rmsprop_v().begin(), m.rmsprop_v().end()},
                        {m.staleness_histogram().begin(), m.staleness_histogram().end()}, counts);
        !s.ok()) {
      spdlog::error("cannot resume from {}: {}", options_.run_dir, s.message());
      return false;
    }
    obs_totals_ = ckpt->obs_totals;
    normalizer_.Update(obs_totals_);
    socket_.set_run_id(m.run_id());
    env_steps_ = m.env_steps();
    episodes_ = m.episodes();
    socket_.RestoreTraffic(m.wire_bytes_in(), m.wire_bytes_out());
    pushes_total_ = m.pushes_total();
    evals_.set_next_steps(m.next_eval_steps());
    next_learner_id_ = m.next_learner_id();
    elapsed_before_ = m.elapsed_seconds();
    best_eval_ = m.best_eval_return();
    if (Status s = run::TruncateA3cMetrics(options_.run_dir, env_steps_); !s.ok()) {
      spdlog::error("cannot resume: {}", s.message());
      return false;
    }
    spdlog::info("resumed A3C run {} at {} env steps (version {}) from {}", socket_.run_id(),
                 env_steps_, ps_.version(), from);
  } else {
    if (Status s = common::ValidateA3cConfig(config_); !s.ok()) {
      spdlog::error("{}", s.message());
      return false;
    }
    socket_.set_run_id(run::NewRunId());
    if (!options_.init_from.empty()) {
      if (Status s = WarmStart(options_.init_from); !s.ok()) {
        spdlog::error("cannot warm-start from {}: {}", options_.init_from, s.message());
        return false;
      }
      spdlog::info("warm start from {}", options_.init_from);
    }
  }
  OpenRunOptions open{
      .bind = {options_.bind, options_.curve, options_.insecure, config_.heartbeat_ms, "learner"},
      .run_dir = options_.run_dir,
      .quiet = options_.quiet,
      .first_checkpoint = {},
      .on_listening = options_.on_listening};
  if (!options_.resume)
    open.first_checkpoint = [this] { return Checkpoint(); };  // the initial state
  if (!OpenRun(open, &socket_, &reporter_)) return false;
  gradient_.resize(static_cast<size_t>(model_.num_params()));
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
      ps_.ForgetWorker(m.identity);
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
  auto [l, inserted] =
      learners_.Join(identity, hello.worker_name().substr(0, 128), "", NowMs(), PushRate(config_));
  if (inserted) {
    l.learner_id = next_learner_id_++;
  } else {
    ps_.ForgetWorker(identity);  // registering again restarts its push numbers
  }
  l.pushes = 0;
  l.sent_version.reset();  // it pulls first
  l.deferred_answer.reset();
  spdlog::info("learner {} joined as learner {} ({} connected)", l.name, l.learner_id,
               learners_.size());
  wire::Welcome welcome;
  welcome.set_run_id(socket_.run_id());
  proto::ToWire(config_, welcome.mutable_a3c_config());
  welcome.set_learner_id(l.learner_id);
  SendTo(identity, wire::WELCOME, welcome);
}

void Server::SendParams(const std::string& identity, uint64_t push_seq, bool applied) {
  wire::A3cParams p;
  p.set_version(ps_.version());
  p.mutable_params()->Assign(ps_.params().begin(), ps_.params().end());
  p.mutable_obs_mean()->Assign(normalizer_.mean().begin(), normalizer_.mean().end());
  p.mutable_obs_std()->Assign(normalizer_.std().begin(), normalizer_.std().end());
  p.set_push_seq(push_seq);
  p.set_applied(applied);
  SendTo(identity, wire::A3C_PARAMS, p);
  if (Learner* l = learners_.Find(identity)) {
    l->sent_version = ps_.version();
    l->params_sent_ms = NowMs();
  }
}

// A learner pulls once per registration, and again only if the parameters
// it was sent did not decode. A pull while it holds parameters sent less than
// a heartbeat ago, or beyond its rate, is answered later (Tick), once: pulls
// cannot make the server send a flood of parameters.
void Server::HandlePull(const std::string& identity, Learner& l) {
  const int64_t now = NowMs();
  if (l.deferred_answer || (l.sent_version && now - l.params_sent_ms < config_.heartbeat_ms) ||
      !l.rate.Take(now)) {
    if (!l.deferred_answer) {
      l.deferred_answer = 0;
      l.deferred_until_ms = l.sent_version ? l.params_sent_ms + config_.heartbeat_ms : now;
    }
    return Reject(
        proto::Reject::kRateLimited, identity,
        "pull from " + l.name + " while it holds fresh parameters, or too often: answered later");
  }
  SendParams(identity, 0, false);
}

// A push is checked in this order: its contents (ValidateA3cPush) and the
// parameter server's rules (finite, no future version, a new sequence
// number), without applying it; then that it answers the parameters last sent
// to the learner (one push in flight, computed on them); then the learner's
// rate. A refused push is answered with the current parameters only when the
// learner may have them (none fresher sent since, and its rate allows), so an
// honest learner goes on and a flood of pushes gets no flood of answers.
void Server::HandlePush(const std::string& identity, Learner& l, const wire::A3cPush& push) {
  ++pushes_total_;
  const int n = model_.num_params();
  const int64_t now = NowMs();
  const std::string which = "push " + std::to_string(push.push_seq()) + " from " + l.name + ": ";
  auto refuse = [&](proto::Reject kind, const std::string& why) {
    Reject(kind, identity, which + why);
    if (l.sent_version && l.rate.Take(now)) SendParams(identity, push.push_seq(), false);
  };
  auto stats = proto::ValidateA3cPush(config_, n, push);
  if (!stats.ok()) return refuse(proto::Reject::kInvalid, stats.status().message());
  for (int k = 0; k < n; ++k) gradient_[static_cast<size_t>(k)] = push.gradient(k);
  const Push p{identity, push.push_seq(), push.version(), gradient_};
  switch (ps_.Check(p)) {
    case PushOutcome::kInvalid:
      ps_.Apply(p);  // counted, not applied
      return refuse(proto::Reject::kInvalid, "gradient not finite, or computed on version " +
                                                 std::to_string(push.version()) +
                                                 " (the server is at " +
                                                 std::to_string(ps_.version()) + ")");
    case PushOutcome::kDuplicate:
      ps_.Apply(p);  // counted, not applied
      return refuse(proto::Reject::kDuplicate, "seen already");
    case PushOutcome::kApplied:
    case PushOutcome::kDroppedStale:
      break;
  }
  if (!l.sent_version) {  // the answer to its previous push (or pull) is on its way
    return Reject(proto::Reject::kInFlight, identity,
                  which + "before the answer to its previous push");
  }
  const uint64_t sent = *l.sent_version;
  l.sent_version.reset();
  if (!l.rate.Take(now)) {  // answered once the rate allows (Tick)
    l.deferred_answer = push.push_seq();
    l.deferred_until_ms = now;
    return Reject(proto::Reject::kRateLimited, identity,
                  which + "beyond " + std::to_string(PushRate(config_)) +
                      " a second, the most an honest learner makes");
  }
  if (push.version() != sent) {
    Reject(proto::Reject::kInvalid, identity,
           which + "computed on version " + std::to_string(push.version()) +
               ", but it was sent version " + std::to_string(sent));
    return SendParams(identity, push.push_seq(), false);
  }
  const PushOutcome outcome = ps_.Apply(p, LrScale());
  // The rollout's steps and observations are real either way; only the
  // gradient of a too-stale push is dropped.
  ++l.pushes;
  obs_totals_.Merge(*stats);
  normalizer_.Update(obs_totals_);
  env_steps_ += push.steps();
  interval_.steps += push.steps();
  ++interval_.pushes;
  interval_.policy_loss += push.policy_loss();
  interval_.value_loss += push.value_loss();
  interval_.entropy += push.entropy();
  for (const auto& e : push.episodes()) {
    ++episodes_;
    recent_returns_.push_back(e.ret());
    if (recent_returns_.size() > kReturnWindow) recent_returns_.pop_front();
  }
  MaybeSnapshotForEvaluation();
  SendParams(identity, push.push_seq(), outcome == PushOutcome::kApplied);
}

void Server::Tick() {
  const int64_t now = NowMs();
  const int64_t hb = config_.heartbeat_ms;
  learners_.Tick(
      now, hb,
      [&](const std::string& identity, const Learner& l, int64_t silent_ms) {
        spdlog::warn("learner {} is silent for {} ms: presumed dead", l.name, silent_ms);
        ps_.ForgetWorker(identity);
      },
      [&](const std::string& identity) { SendTo(identity, wire::HEARTBEAT, wire::Heartbeat{}); });
  for (auto& [identity, l] : learners_) {  // answers the rate held back, as it allows
    if (l.deferred_answer && now >= l.deferred_until_ms && l.rate.Take(now)) {
      const uint64_t seq = *l.deferred_answer;
      l.deferred_answer.reset();
      SendParams(identity, seq, false);
    }
  }
  socket_.LogAuthFailures(now);
  evals_.Collect(false,
                 [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
  evals_.StartNext(config_, model_.policy_params());
  if (!failed() &&
      std::chrono::duration<double>(Clock::now() - interval_.start).count() >= kReportSeconds) {
    Report();
  }
  if (!failed() && std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
                       config_.checkpoint_every_s) {
    Checkpoint();
  }
}

void Server::MaybeSnapshotForEvaluation() {
  if (!evals_.Due(env_steps_, config_.eval_every_steps)) return;
  evals_.Take({.env_steps = env_steps_,
               .version = ps_.version(),
               .elapsed = Elapsed(),
               .train_return = TrainReturn(),
               .params = ps_.params(),
               .obs_totals = obs_totals_,
               .obs_mean = normalizer_.mean(),
               .obs_std = normalizer_.std()},
              config_.eval_every_steps);
}

void Server::Evaluated(const A3cEvalSnapshot& s, const A3cEvalResult& r) {
  RunReport report;
  report.Add("row", "eval")
      .Add("env_steps_total", s.env_steps)
      .Add("elapsed_seconds", s.elapsed)
      .Add("version", s.version)
      .Add("mean_return", s.train_return)
      .Add("eval_return", r.mean, "eval/return")
      .Add("eval_std", r.std)
      .Add("eval_steps", r.steps);
  char line[160];
  std::snprintf(line, sizeof line, "eval at %llu steps: %.2f +- %.2f over %d episodes (best %.2f)",
                static_cast<unsigned long long>(s.env_steps), r.mean, r.std, config_.eval_episodes,
                std::max(best_eval_, r.mean));
  Write(static_cast<int64_t>(s.env_steps), report, line);
  if (r.mean <= best_eval_) return;
  best_eval_ = r.mean;
  wire::A3cCheckpoint c = MakeCheckpoint();
  c.mutable_params()->Assign(s.params.begin(), s.params.end());
  proto::ToWire(s.obs_totals, c.mutable_obs_totals());
  c.set_env_steps(s.env_steps);
  c.set_version(s.version);
  if (Status st = run::WriteCheckpointFile(options_.run_dir + "/checkpoints/best.pb", c);
      !st.ok()) {
    Fail("best checkpoint", st);
  }
}

void Server::Write(int64_t step, const RunReport& report, const std::string& line) {
  if (Status st = reporter_->Write(step, report, "at " + std::to_string(step) + " env steps", line);
      !st.ok()) {
    Fail(st);
  }
}

void Server::Report() {
  const double secs = std::chrono::duration<double>(Clock::now() - interval_.start).count();
  const double sps = static_cast<double>(interval_.steps) / secs;
  const double pps = static_cast<double>(interval_.pushes) / secs;
  const double np = std::max<double>(1.0, static_cast<double>(interval_.pushes));
  const auto& hist = ps_.staleness_histogram();
  double stale_sum = 0, stale_n = 0;
  for (size_t s = 0; s < hist.size(); ++s) {
    stale_sum += static_cast<double>(s) * static_cast<double>(hist[s]);
    stale_n += static_cast<double>(hist[s]);
  }
  double log_std = 0;
  for (int k = 0; k < common::kPolicyActionSize; ++k) {
    log_std += ps_.params()[static_cast<size_t>(model_.policy_params() + k)];
  }
  log_std /= common::kPolicyActionSize;
  const double elapsed = Elapsed();
  const uint64_t bytes_in = socket_.bytes_in() - interval_.bytes_in0;
  const uint64_t bytes_out = socket_.bytes_out() - interval_.bytes_out0;

  RunReport r;
  r.Add("row", "progress")
      .Add("env_steps_total", env_steps_)
      .Add("elapsed_seconds", elapsed)
      .Add("version", ps_.version())
      .Add("mean_return", TrainReturn(), "train/mean_return")
      .Add("eval_return", nullptr)
      .Add("episodes", episodes_)
      .Add("steps_per_second", sps, "perf/env_steps_per_second")
      .Add("pushes_per_second", pps, "perf/pushes_per_second")
      .Add("pushes_applied", ps_.count(PushOutcome::kApplied))
      .Add("pushes_stale", ps_.count(PushOutcome::kDroppedStale))
      .Add("pushes_duplicate", ps_.count(PushOutcome::kDuplicate))
      .Add("pushes_invalid", ps_.count(PushOutcome::kInvalid))
      .Add("staleness_histogram", hist)
      .Add("staleness_mean", stale_n > 0 ? stale_sum / stale_n : 0.0, "perf/staleness_mean")
      .Add("lr_scale", LrScale())
      .Add("policy_loss", interval_.policy_loss / np, "train/policy_loss")
      .Add("value_loss", interval_.value_loss / np, "train/value_loss")
      .Add("entropy", interval_.entropy / np)
      .Add("log_std", log_std, "train/log_std")
      .Add("workers", learners_.size(), "run/workers")
      .Add("bytes_in", bytes_in)
      .Add("bytes_out", bytes_out)
      .Add("bytes_in_per_second", static_cast<double>(bytes_in) / secs)
      .Add("bytes_out_per_second", static_cast<double>(bytes_out) / secs)
      .Add("rejected", socket_.RejectsJson())
      .Add("auth", socket_.AuthJson());
  char eval[32] = "       -";
  if (evals_.last_mean()) std::snprintf(eval, sizeof eval, "%8.2f", *evals_.last_mean());
  const double left =
      static_cast<double>(config_.total_steps - std::min(env_steps_, config_.total_steps));
  char line[320];
  std::snprintf(
      line, sizeof line,
      "steps %11llu / %llu (%5.1f%%) %6.0f/s | pushes %5.0f/s stale %llu dup %llu | "
      "return %8.2f | eval %s | workers %2zu | wire %6.1f/%6.1f MB/s | %7.1f s, ETA %5.0f s",
      static_cast<unsigned long long>(env_steps_),
      static_cast<unsigned long long>(config_.total_steps),
      100.0 * static_cast<double>(env_steps_) / static_cast<double>(config_.total_steps), sps, pps,
      static_cast<unsigned long long>(ps_.count(PushOutcome::kDroppedStale)),
      static_cast<unsigned long long>(ps_.count(PushOutcome::kDuplicate)), TrainReturn(), eval,
      learners_.size(), static_cast<double>(bytes_in) / secs / 1e6,
      static_cast<double>(bytes_out) / secs / 1e6, elapsed, sps > 0 ? left / sps : 0.0);
  Write(static_cast<int64_t>(env_steps_), r, line);
  StartInterval();
}

wire::A3cCheckpoint Server::MakeCheckpoint() const {
  wire::A3cCheckpoint c;
  c.set_format_version(run::kA3cCheckpointFormat);
  c.set_run_id(socket_.run_id());
  proto::ToWire(config_, c.mutable_config());
  c.set_version(ps_.version());
  c.mutable_params()->Assign(ps_.params().begin(), ps_.params().end());
  c.mutable_rmsprop_v()->Assign(ps_.optimizer_state().begin(), ps_.optimizer_state().end());
  proto::ToWire(obs_totals_, c.mutable_obs_totals());
  c.set_env_steps(env_steps_);
  c.set_episodes(episodes_);
  c.set_elapsed_seconds(Elapsed());
  c.set_best_eval_return(best_eval_);
  c.set_wire_bytes_in(socket_.bytes_in());
  c.set_wire_bytes_out(socket_.bytes_out());
  c.set_next_eval_steps(evals_.next_steps());
  c.set_next_learner_id(next_learner_id_);
  const auto& hist = ps_.staleness_histogram();
  c.mutable_staleness_histogram()->Assign(hist.begin(), hist.end());
  c.set_pushes_applied(ps_.count(PushOutcome::kApplied));
  c.set_pushes_stale(ps_.count(PushOutcome::kDroppedStale));
  c.set_pushes_duplicate(ps_.count(PushOutcome::kDuplicate));
  c.set_pushes_invalid(ps_.count(PushOutcome::kInvalid));
  c.set_pushes_total(pushes_total_);
  return c;
}

bool Server::Checkpoint() {
  last_checkpoint_ = Clock::now();
  if (Status s = run::SaveA3cCheckpoint(options_.run_dir, MakeCheckpoint()); !s.ok()) {
    Fail("checkpoint at " + std::to_string(env_steps_) + " env steps", s);
    return false;
  }
  last_saved_ = env_steps_;
  return true;
}

void Server::Fail(const Status& s) {
  if (failed()) return;
  failure_ = s.message();
  spdlog::error("writing the {} failed; the run stops", failure_);
}

void Server::Poll(int timeout_ms) {
  socket_.Wait(timeout_ms);
  socket_.Drain(1000, [this](proto::RawMessage& m) {
    Handle(m);
    return !Done();
  });
}

RunOutcome Server::Run() {
  if (!Start()) return {.exit_code = 1};
  spdlog::info("A3C parameter server of run {} listening on {}; run folder {}; {} parameters",
               socket_.run_id(), socket_.endpoint(), options_.run_dir, model_.num_params());
  MaybeSnapshotForEvaluation();  // the initial parameters (new runs)
  while (!Done() && !stop_.load() && !failed()) {
    Poll(5);
    Tick();
  }
  const bool finished = Done() && !failed();
  if (finished) {
    // The run is over: learners leave, then the final evaluation.
    for (const auto& [identity, l] : learners_) SendTo(identity, wire::BYE, wire::Bye{});
    Report();
    evals_.DueAtEnd(env_steps_);  // a final evaluation of the final parameters
    MaybeSnapshotForEvaluation();
  }
  evals_.Finish(
      config_, model_.policy_params(), [this] { return failed(); },
      [this](const A3cEvalSnapshot& s, const A3cEvalResult& r) { Evaluated(s, r); });
  if (!failed() && Checkpoint() && !finished) {
    spdlog::info("stopping at {} env steps: checkpoint written, resume with --resume", env_steps_);
  }
  if (failed()) {
    // What was saved before stays: the files are written atomically.
    spdlog::error(
        "A3C run {} stopped at {} env steps: writing the {}. Its last good checkpoint, {}/"
        "checkpoints/latest.pb{}, is unchanged: free space on the disk or make the run folder "
        "writable, then continue with --resume",
        socket_.run_id(), env_steps_, failure_, options_.run_dir,
        last_saved_ ? " (" + std::to_string(*last_saved_) + " env steps)" : "");
    socket_.LogAuthSummary();
    return {.exit_code = run::kExitWriteFailed};
  }
  spdlog::info(
      "A3C run {} {} after {} env steps, {} pushes ({} applied, {} stale, {} duplicate, "
      "{} invalid); rejected messages: {}",
      socket_.run_id(), finished ? "finished" : "stopped", env_steps_, pushes_total_,
      ps_.count(PushOutcome::kApplied), ps_.count(PushOutcome::kDroppedStale),
      ps_.count(PushOutcome::kDuplicate), ps_.count(PushOutcome::kInvalid),
      socket_.rejects().Summary());
  socket_.LogAuthSummary();
  return {.exit_code = 0, .finished = finished};
}

}  // namespace

RunOutcome RunA3cServer(const A3cServerOptions& options, const std::atomic<bool>& stop) {
  Server s(options, stop);
  return s.Run();
}

}  // namespace strider::coordinator
