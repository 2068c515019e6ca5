#include "worker/a3c_worker.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/a3c_shape.h"
#include "proto/a3c_messages.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/security.h"
#include "proto/transport.h"
#include "worker/a3c_learner.h"

namespace strider::worker {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

using Clock = std::chrono::steady_clock;
int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch())
      .count();
}

enum class Exit { kNone, kDone, kFatal };

// One learner thread's connection and state.
class LearnerLoop {
 public:
  LearnerLoop(const A3cWorkerOptions& o, std::string name) : o_(o), name_(std::move(name)) {}
  int Run();

 private:
  void Connect();
  void SendHello();
  template <typename M>
  void Send(wire::Kind kind, const M& body);
  Exit HandleMessage(proto::RawMessage& m);
  void HandleWelcome(const wire::Welcome& w);
  void HandleParams(const wire::A3cParams& p);
  void PushRollout();

  A3cWorkerOptions o_;
  std::string name_;
  zmq::context_t context_{1};
  std::unique_ptr<zmq::socket_t> socket_;
  proto::WireLimits limits_;
  proto::RejectCounters rejects_;
  std::string run_id_;
  std::optional<common::A3cConfig> config_;
  std::unique_ptr<A3cLearner> learner_;
  std::vector<double> params_;
  uint64_t version_ = 0;
  bool have_params_ = false;  // and no push outstanding: ready for a rollout
  bool registered_ = false;
  uint64_t seq_ = 0, push_seq_ = 0, pushes_ = 0, steps_ = 0;
  int64_t last_heard_ms_ = 0, last_sent_ms_ = 0, last_contact_ms_ = 0;
  int backoff_ms_ = 100;
  int64_t reconnect_at_ms_ = 0;  // when to replace the socket; 0 = not planned
  std::minstd_rand rng_{static_cast<uint32_t>(std::random_device{}())};
};

template <typename M>
void LearnerLoop::Send(wire::Kind kind, const M& body) {
  wire::Header h;
  h.set_protocol_version(proto::kProtocolVersion);
  h.set_run_id(run_id_);
  h.set_kind(kind);
  h.set_seq(++seq_);
  proto::Send(*socket_, nullptr, h, body);
  last_sent_ms_ = NowMs();
}

void LearnerLoop::Connect() {
  socket_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::dealer);
  proto::ConfigureSocket(*socket_, limits_);
  if (o_.curve) proto::ApplyCurveClient(*socket_, *o_.curve);
  socket_->connect(o_.connect);  // a new socket resolves the host name again
  SendHello();
  last_heard_ms_ = NowMs();
}

void LearnerLoop::SendHello() {
  registered_ = false;
  have_params_ = false;
  push_seq_ = 0;  // numbered per registration
  wire::Hello hello;
  hello.set_worker_name(name_);
  hello.set_algorithm(wire::ALGO_A3C);
  Send(wire::HELLO, hello);
}

void LearnerLoop::HandleWelcome(const wire::Welcome& w) {
  auto config = proto::FromWire(w.a3c_config());
  if (!config.ok()) {
    rejects_.Add(proto::Reject::kInvalid);
    spdlog::error("server sent an unusable A3C {}", config.status().message());
    return;
  }
  if (!config_ || !proto::SameA3cConfig(*config_, *config) || run_id_ != w.run_id()) {
    // A new run (or this learner's first): new walkers under the server's learner index.
    config_ = *config;
    learner_ = std::make_unique<A3cLearner>(*config_, w.learner_id());
    spdlog::info("{} joined run {} as learner {} ({} environments)", name_, w.run_id(),
                 w.learner_id(), config_->envs_per_learner);
  }
  run_id_ = w.run_id();
  registered_ = true;
  backoff_ms_ = 100;
  Send(wire::A3C_PULL, wire::A3cPull{});
}

void LearnerLoop::HandleParams(const wire::A3cParams& p) {
  if (auto err = proto::ValidateA3cParams(p, learner_->model().num_params())) {
    rejects_.Add(proto::Reject::kInvalid);
    spdlog::warn("dropped parameters from the server ({}); pulling again", *err);
    return Send(wire::A3C_PULL, wire::A3cPull{});
  }
  params_.assign(p.params().begin(), p.params().end());
  learner_->SetNormalizer({p.obs_mean().begin(), p.obs_mean().end()},
                          {p.obs_std().begin(), p.obs_std().end()});
  version_ = p.version();
  have_params_ = true;
}

void LearnerLoop::PushRollout() {
  const RolloutResult r = learner_->Rollout(params_);
  wire::A3cPush push;
  push.set_push_seq(++push_seq_);
  push.set_version(version_);
  push.mutable_gradient()->Reserve(static_cast<int>(r.gradient.size()));
  for (double g : r.gradient) push.add_gradient(static_cast<float>(g));
  push.set_steps(static_cast<uint32_t>(r.steps));
  proto::ToWire(learner_->TakeObsStats(), push.mutable_obs_stats());
  for (size_t k = 0; k < r.finished_returns.size(); ++k) {
    auto* e = push.add_episodes();
    e->set_ret(r.finished_returns[k]);
    e->set_steps(static_cast<uint32_t>(r.finished_lengths[k]));
  }
  push.set_policy_loss(r.loss.policy);
  push.set_value_loss(r.loss.value);
  push.set_entropy(r.loss.entropy);
  have_params_ = false;
  Send(wire::A3C_PUSH, push);
  ++pushes_;
  steps_ += static_cast<uint64_t>(r.steps);
}

Exit LearnerLoop::HandleMessage(proto::RawMessage& m) {
  wire::Header h;
  if (auto rej = proto::DecodeHeader(m.header, limits_, "", &h)) {
    rejects_.Add(rej->kind);
    spdlog::warn("dropped a message from the server: {}", rej->message);
    return rej->kind == proto::Reject::kWrongVersion ? Exit::kFatal : Exit::kNone;
  }
  last_heard_ms_ = last_contact_ms_ = NowMs();
  reconnect_at_ms_ = 0;
  switch (h.kind()) {
    case wire::WELCOME: {
      wire::Welcome w;
      if (proto::DecodeBody(m.body, limits_, &w)) break;
      HandleWelcome(w);
      break;
    }
    case wire::A3C_PARAMS: {
      wire::A3cParams p;
      if (proto::DecodeBody(m.body, limits_, &p)) break;
      if (registered_ && h.run_id() == run_id_ && learner_) HandleParams(p);
      break;
    }
    case wire::HEARTBEAT:
      break;
    case wire::REJECT: {
      wire::Reject r;
      (void)proto::DecodeBody(m.body, limits_, &r);
      if (r.fatal()) {
        spdlog::error("the server refuses this worker: {}", r.reason());
        return Exit::kFatal;
      }
      spdlog::warn("server refused a message ({}); registering again", r.reason());
      SendHello();
      break;
    }
    case wire::BYE:
      spdlog::info("{}: the server says the run is over; {} pushes, {} env steps", name_, pushes_,
                   steps_);
      return Exit::kDone;
    default:
      rejects_.Add(proto::Reject::kUnexpected);
      break;
  }
  return Exit::kNone;
}

int LearnerLoop::Run() {
  last_contact_ms_ = NowMs();
  Connect();
  spdlog::info("A3C learner {} connecting to {}", name_, o_.connect);
  while (!g_stop.load()) {
    zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0}};
    proto::PollIn(items[0], have_params_ ? 0 : 5);
    for (;;) {
      proto::RawMessage m;
      const auto st = proto::Receive(*socket_, false, &m);
      if (st == proto::RecvStatus::kNone) break;
      if (st == proto::RecvStatus::kBadFrames) {
        rejects_.Add(proto::Reject::kTruncated);
        continue;
      }
      const Exit e = HandleMessage(m);
      if (e == Exit::kDone) return 0;
      if (e == Exit::kFatal) return 2;
    }
    if (have_params_ && registered_) PushRollout();
    const int64_t now = NowMs();
    const int64_t hb = config_ ? config_->heartbeat_ms : 1000;
    if (now - last_sent_ms_ >= hb) Send(wire::HEARTBEAT, wire::Heartbeat{});
    if (reconnect_at_ms_ == 0 && now - last_heard_ms_ > 3 * hb) {
      if (o_.give_up_after_ms > 0 && now - last_contact_ms_ > o_.give_up_after_ms) {
        spdlog::error("no parameter server at {} for {} ms: giving up", o_.connect,
                      now - last_contact_ms_);
        return 1;
      }
      // Half to all of the back-off, so that learners that lost the same
      // server do not all come back in the same millisecond.
      const int64_t delay =
          backoff_ms_ / 2 +
          static_cast<int64_t>(rng_() % static_cast<uint32_t>(backoff_ms_ / 2 + 1));
      spdlog::warn("server at {} silent for {} ms: reconnecting in {} ms", o_.connect,
                   now - last_heard_ms_, delay);
      reconnect_at_ms_ = now + delay;
    }
    // Polling goes on while it waits: if the old socket gets through (ZeroMQ
    // reconnects it by itself), the new one is not needed.
    if (reconnect_at_ms_ != 0 && now >= reconnect_at_ms_) {
      reconnect_at_ms_ = 0;
      backoff_ms_ = std::min(backoff_ms_ * 2, o_.max_backoff_ms);
      Connect();
    }
  }
  Send(wire::BYE, wire::Bye{});
  return 0;
}

}  // namespace

int RunA3cWorker(const A3cWorkerOptions& options) {
  g_stop.store(false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::string base = options.name;
  if (base.empty()) {
    char host[256] = "host";
    gethostname(host, sizeof host - 1);
    base = std::string(host) + ":" + std::to_string(getpid());
  }
  const int n = std::max(1, options.learners);
  if (n == 1) return LearnerLoop(options, base).Run();
  std::vector<int> codes(static_cast<size_t>(n), 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) {
    threads.emplace_back([&, t] {
      codes[static_cast<size_t>(t)] = LearnerLoop(options, base + "/" + std::to_string(t)).Run();
    });
  }
  for (auto& t : threads) t.join();
  return *std::max_element(codes.begin(), codes.end());
}

}  // namespace strider::worker
