#include "worker/es_worker.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "proto/codec.h"
#include "proto/convert.h"
#include "worker/server_link.h"
#include "worker/unit_evaluator.h"

namespace strider::worker {
namespace {

// Units kept in flight per evaluation thread: one running, one queued, so a
// thread never waits for a round trip to the coordinator.
constexpr int kUnitsPerThread = 2;

struct Job {
  wire::WorkUnit unit;
  std::shared_ptr<const PolicySnapshot> snapshot;
};

// The evaluation threads and the queues between them and the I/O thread.
class EvalPool {
 public:
  EvalPool(const config::EsConfig& config, int threads) {
    for (int t = 0; t < threads; ++t) {
      threads_.emplace_back([this, config] { Loop(config); });
    }
  }
  ~EvalPool() {
    {
      std::lock_guard<std::mutex> l(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void Push(Job job) {
    {
      std::lock_guard<std::mutex> l(mu_);
      // Units of older generations still queued would only come back stale.
      const uint64_t g = job.unit.generation();
      for (auto it = jobs_.begin(); it != jobs_.end();) {
        it = it->unit.generation() < g ? (++dropped_, jobs_.erase(it)) : it + 1;
      }
      jobs_.push_back(std::move(job));
    }
    cv_.notify_one();
  }
  // Finished results, and how many queued jobs were dropped as outdated.
  std::deque<wire::UnitResult> TakeResults(int* dropped) {
    std::lock_guard<std::mutex> l(mu_);
    *dropped = dropped_;
    dropped_ = 0;
    std::deque<wire::UnitResult> out;
    out.swap(results_);
    return out;
  }

 private:
  void Loop(const config::EsConfig& config) {
    UnitEvaluator evaluator(config);
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> l(mu_);
        cv_.wait(l, [this] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      wire::UnitResult r = evaluator.Evaluate(job.unit, *job.snapshot);
      std::lock_guard<std::mutex> l(mu_);
      results_.push_back(std::move(r));
    }
  }
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  std::deque<wire::UnitResult> results_;
  int dropped_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

class Worker {
 public:
  Worker(const WorkerOptions& o, const std::atomic<bool>& stop)
      : o_(o), stop_(stop), link_(o.connection, "coordinator", [this] { Hello(); }) {
    if (o_.connection.name.empty()) o_.connection.name = DefaultWorkerName();
  }
  Status Run();

 private:
  void Hello();
  // Returns false when the worker should exit.
  bool HandleMessage(proto::RawMessage& m);
  void HandleWelcome(const wire::Welcome& w);
  void HandleUnit(wire::WorkUnit& unit);
  void RequestWork(int n);

  WorkerOptions o_;
  const std::atomic<bool>& stop_;  // set by the caller: say BYE and exit
  ServerLink link_;
  std::optional<config::EsConfig> config_;
  std::unique_ptr<EvalPool> pool_;
  std::shared_ptr<const PolicySnapshot> snapshot_;
  int in_flight_ = 0;
  bool registered_ = false;
  uint64_t units_done_ = 0;
};

void Worker::Hello() {
  registered_ = false;
  wire::Hello hello;
  hello.set_worker_name(o_.connection.name);
  link_.Send(wire::HELLO, hello);
}

void Worker::RequestWork(int n) {
  for (int k = 0; k < n; ++k) link_.Send(wire::WORK_REQUEST, wire::WorkRequest{});
}

void Worker::HandleWelcome(const wire::Welcome& w) {
  auto config = proto::FromWire(w.config());
  if (!config.ok()) return link_.DropUnusable("the coordinator's WELCOME", config.status());
  const bool same = config_ && proto::SameConfig(*config_, *config);
  if (!same) {
    pool_.reset();  // joins the old threads
    in_flight_ = 0;
    snapshot_.reset();
    config_ = *config;
    pool_ = std::make_unique<EvalPool>(*config_, o_.threads);
  }
  if (link_.run_id() != w.run_id()) {
    spdlog::info("joined run {} with {} thread(s)", w.run_id(), o_.threads);
  }
  link_.Welcomed(w.run_id());
  registered_ = true;
  RequestWork(kUnitsPerThread * o_.threads - in_flight_);
}

void Worker::HandleUnit(wire::WorkUnit& unit) {
  if (unit.has_data()) {
    if (Status err = ValidateGenerationData(unit.data(), *config_); !err.ok()) {
      link_.DropUnusable("a work unit", err);
      return RequestWork(1);
    }
    snapshot_ = std::make_shared<const PolicySnapshot>(SnapshotFromWire(unit.data()));
    unit.clear_data();
  }
  if (!snapshot_ || snapshot_->generation != unit.generation()) {
    link_.DropUnusable("a work unit",
                       Status::InvalidArgument("generation " + std::to_string(unit.generation()) +
                                               " came without its data"));
    return RequestWork(1);
  }
  ++in_flight_;
  pool_->Push(Job{std::move(unit), snapshot_});
}

bool Worker::HandleMessage(proto::RawMessage& m) {
  const std::optional<wire::Header> triaged =
      link_.Triage(m, [&](wire::Welcome& w) { HandleWelcome(w); });
  if (!triaged) return !link_.refused();
  const wire::Header& h = *triaged;
  switch (h.kind()) {
    case wire::WORK_UNIT:
      // Also while registering again (a refusal makes the worker say HELLO
      // once more): a unit of this run sent before the coordinator heard that
      // HELLO is still this worker's, and the coordinator waits for its result.
      if (!pool_ || link_.run_id().empty() || h.run_id() != link_.run_id()) break;
      link_.DecodeThen<wire::WorkUnit>(m, [&](wire::WorkUnit& u) { HandleUnit(u); });
      break;
    case wire::BYE:
      spdlog::info("coordinator says the run is over; {} unit(s) done", units_done_);
      link_.SayBye();  // the answer the coordinator waits for (coordinator/farewell.h)
      return false;
    default:
      link_.rejects().Add(proto::Reject::kUnexpected);
      break;
  }
  return true;
}

Status Worker::Run() {
  link_.Connect();
  spdlog::info("worker {} connecting to {}", o_.connection.name, o_.connection.connect);
  while (!stop_.load()) {
    if (!link_.Drain(5, [this](proto::RawMessage& m) { return HandleMessage(m); })) {
      return link_.refusal();  // Ok after BYE
    }
    if (pool_) {
      int dropped = 0;
      auto results = pool_->TakeResults(&dropped);
      in_flight_ -= dropped;
      if (registered_ && dropped > 0) RequestWork(dropped);
      for (auto& r : results) {
        --in_flight_;
        ++units_done_;
        if (const auto& m = link_.worker_metrics()) {
          uint64_t steps = 0;
          for (const auto& e : r.outcomes()) steps += e.steps();
          m->units->Increment();
          m->env_steps->Increment(static_cast<double>(steps));
        }
        link_.Send(wire::UNIT_RESULT, r);
        if (registered_) RequestWork(1);
      }
    }
    if (!link_.Tick(config_ ? config_->heartbeat_ms : 1000)) return link_.GaveUp();
  }
  link_.SayBye();
  return Status::Ok();
}

}  // namespace

Status RunEsWorker(const WorkerOptions& options, const std::atomic<bool>& stop) {
  Worker w(options, stop);
  return w.Run();
}

}  // namespace strider::worker
