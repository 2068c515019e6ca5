#include "worker/a3c_worker.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "config/a3c_shape.h"
#include "proto/a3c_messages.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "worker/a3c_learner.h"
#include "worker/server_link.h"

namespace strider::worker {
namespace {

enum class Exit { kNone, kDone, kFatal };

// One learner thread's connection and state.
class LearnerLoop {
 public:
  LearnerLoop(const A3cWorkerOptions& o, std::string name, const std::atomic<bool>& stop)
      : name_(std::move(name)),
        stop_(stop),
        link_(o.connection, "parameter server", [this] { Hello(); }),
        connect_(o.connection.connect) {}
  Status Run();

 private:
  void Hello();
  Exit HandleMessage(proto::RawMessage& m);
  void HandleWelcome(const wire::Welcome& w);
  void HandleParams(const wire::A3cParams& p);
  void PushRollout();

  std::string name_;
  const std::atomic<bool>& stop_;  // set by the caller: say BYE and exit
  ServerLink link_;
  std::string connect_;
  std::optional<config::A3cConfig> config_;
  std::unique_ptr<A3cLearner> learner_;
  std::vector<double> params_;
  uint64_t version_ = 0;
  bool have_params_ = false;  // and no push outstanding: ready for a rollout
  bool registered_ = false;
  uint64_t push_seq_ = 0, pushes_ = 0, steps_ = 0;
};

void LearnerLoop::Hello() {
  registered_ = false;
  have_params_ = false;
  push_seq_ = 0;  // numbered per registration
  wire::Hello hello;
  hello.set_worker_name(name_);
  hello.set_algorithm(wire::ALGO_A3C);
  link_.Send(wire::HELLO, hello);
}

void LearnerLoop::HandleWelcome(const wire::Welcome& w) {
  auto config = proto::FromWire(w.a3c_config());
  if (!config.ok()) return link_.DropUnusable("the server's WELCOME", config.status());
  if (!config_ || !proto::SameConfig(*config_, *config) || link_.run_id() != w.run_id()) {
    // A new run (or this learner's first): new walkers under the server's learner index.
    config_ = *config;
    learner_ = std::make_unique<A3cLearner>(*config_, w.learner_id());
    spdlog::info("{} joined run {} as learner {} ({} environments)", name_, w.run_id(),
                 w.learner_id(), config_->envs_per_learner);
  }
  link_.Welcomed(w.run_id());
  registered_ = true;
  link_.Send(wire::A3C_PULL, wire::A3cPull{});
}

void LearnerLoop::HandleParams(const wire::A3cParams& p) {
  if (Status err = proto::ValidateA3cParams(p, learner_->model().num_params()); !err.ok()) {
    link_.DropUnusable("parameters from the server (pulling again)", err);
    return link_.Send(wire::A3C_PULL, wire::A3cPull{});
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
  link_.Send(wire::A3C_PUSH, push);
  ++pushes_;
  steps_ += static_cast<uint64_t>(r.steps);
  if (const auto& m = link_.worker_metrics()) {
    m->pushes->Increment();
    m->env_steps->Increment(static_cast<double>(r.steps));
  }
}

Exit LearnerLoop::HandleMessage(proto::RawMessage& m) {
  const std::optional<wire::Header> triaged =
      link_.Triage(m, [&](wire::Welcome& w) { HandleWelcome(w); });
  if (!triaged) return link_.refused() ? Exit::kFatal : Exit::kNone;
  const wire::Header& h = *triaged;
  switch (h.kind()) {
    case wire::A3C_PARAMS:
      if (!registered_ || h.run_id() != link_.run_id() || !learner_) break;
      link_.DecodeThen<wire::A3cParams>(m, [&](wire::A3cParams& p) { HandleParams(p); });
      break;
    case wire::BYE:
      spdlog::info("{}: the server says the run is over; {} pushes, {} env steps", name_, pushes_,
                   steps_);
      link_.SayBye();  // the answer the server waits for (coordinator/farewell.h)
      return Exit::kDone;
    default:
      link_.rejects().Add(proto::Reject::kUnexpected);
      break;
  }
  return Exit::kNone;
}

Status LearnerLoop::Run() {
  link_.Connect();
  spdlog::info("A3C learner {} connecting to {}", name_, connect_);
  Exit exit = Exit::kNone;
  while (!stop_.load()) {
    // No wait when a rollout is ready to go: the learner is the bottleneck.
    link_.Drain(have_params_ ? 0 : 5, [&](proto::RawMessage& m) {
      exit = HandleMessage(m);
      return exit == Exit::kNone;
    });
    if (exit == Exit::kDone) return Status::Ok();
    if (exit == Exit::kFatal) return link_.refusal();
    if (have_params_ && registered_) PushRollout();
    if (!link_.Tick(config_ ? config_->heartbeat_ms : 1000)) return link_.GaveUp();
  }
  link_.SayBye();
  return Status::Ok();
}

}  // namespace

Status RunA3cWorker(const A3cWorkerOptions& options, const std::atomic<bool>& stop) {
  const std::string base =
      options.connection.name.empty() ? DefaultWorkerName() : options.connection.name;
  const int n = std::max(1, options.learners);
  if (n == 1) return LearnerLoop(options, base, stop).Run();
  std::vector<Status> ends(static_cast<size_t>(n), Status::Ok());
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) {
    threads.emplace_back([&, t] {
      ends[static_cast<size_t>(t)] =
          LearnerLoop(options, base + "/" + std::to_string(t), stop).Run();
    });
  }
  for (auto& t : threads) t.join();
  // A refusal says the most (the worker was started wrong), then giving up.
  for (StatusCode code : {StatusCode::kInvalidArgument, StatusCode::kUnavailable}) {
    for (const Status& s : ends)
      if (s.code() == code) return s;
  }
  for (const Status& s : ends)
    if (!s.ok()) return s;
  return Status::Ok();
}

}  // namespace strider::worker
