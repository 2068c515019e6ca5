#include "worker/es_worker.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/security.h"
#include "proto/transport.h"
#include "worker/unit_evaluator.h"

namespace strider::worker {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

using Clock = std::chrono::steady_clock;

// Units kept in flight per evaluation thread: one running, one queued, so a
// thread never waits for a round trip to the coordinator.
constexpr int kUnitsPerThread = 2;
int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Job {
  wire::WorkUnit unit;
  std::shared_ptr<const PolicySnapshot> snapshot;
};

// The evaluation threads and the queues between them and the I/O thread.
class EvalPool {
 public:
  EvalPool(const common::EsConfig& config, int threads) {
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
  void Loop(const common::EsConfig& config) {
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
  explicit Worker(const WorkerOptions& o) : o_(o) {
    if (o_.name.empty()) {
      char host[256] = "host";
      gethostname(host, sizeof host - 1);
      o_.name = std::string(host) + ":" + std::to_string(getpid());
    }
  }
  int Run();

 private:
  void Connect();
  template <typename M>
  void Send(wire::Kind kind, const M& body);
  // Returns false when the worker should exit.
  bool HandleMessage(proto::RawMessage& m);
  void HandleWelcome(const wire::Welcome& w);
  void HandleUnit(wire::WorkUnit& unit);
  void RequestWork(int n);
  // Why a CURVE worker may never have heard from its coordinator.
  const char* CurveHint() const {
    return o_.curve && run_id_.empty()
               ? " (CURVE: if the coordinator runs, check that --curve-server-key is its .pub and "
                 "that this worker's .pub is in its --curve-allow)"
               : "";
  }

  WorkerOptions o_;
  zmq::context_t context_{1};
  std::unique_ptr<zmq::socket_t> socket_;
  proto::WireLimits limits_;
  proto::RejectCounters rejects_;
  std::string run_id_;
  std::optional<common::EsConfig> config_;
  std::unique_ptr<EvalPool> pool_;
  std::shared_ptr<const PolicySnapshot> snapshot_;
  int in_flight_ = 0;
  bool registered_ = false;
  bool refused_ = false;  // for good (REJECT marked fatal): exit 2
  uint64_t seq_ = 0;
  int64_t last_heard_ms_ = 0, last_sent_ms_ = 0, last_contact_ms_ = 0;
  int backoff_ms_ = 100;
  int64_t reconnect_at_ms_ = 0;  // when to replace the socket; 0 = not planned
  std::minstd_rand rng_{static_cast<uint32_t>(std::random_device{}())};
  uint64_t units_done_ = 0;
};

template <typename M>
void Worker::Send(wire::Kind kind, const M& body) {
  wire::Header h;
  h.set_protocol_version(proto::kProtocolVersion);
  h.set_run_id(run_id_);
  h.set_kind(kind);
  h.set_seq(++seq_);
  proto::Send(*socket_, nullptr, h, body);
  last_sent_ms_ = NowMs();
}

void Worker::Connect() {
  socket_ = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::dealer);
  proto::ConfigureSocket(*socket_, limits_);
  if (o_.curve) proto::ApplyCurveClient(*socket_, *o_.curve);
  socket_->connect(o_.connect);  // a new socket resolves the host name again
  registered_ = false;
  wire::Hello hello;
  hello.set_worker_name(o_.name);
  Send(wire::HELLO, hello);
  last_heard_ms_ = NowMs();
}

void Worker::RequestWork(int n) {
  for (int k = 0; k < n; ++k) Send(wire::WORK_REQUEST, wire::WorkRequest{});
}

void Worker::HandleWelcome(const wire::Welcome& w) {
  auto config = proto::FromWire(w.config());
  if (!config.ok()) {
    rejects_.Add(proto::Reject::kInvalid);
    spdlog::error("coordinator sent an unusable {}", config.status().message());
    return;
  }
  const bool same = config_ && proto::SameEsConfig(*config_, *config);
  if (!same) {
    pool_.reset();  // joins the old threads
    in_flight_ = 0;
    snapshot_.reset();
    config_ = *config;
    pool_ = std::make_unique<EvalPool>(*config_, o_.threads);
  }
  if (run_id_ != w.run_id())
    spdlog::info("joined run {} with {} thread(s)", w.run_id(), o_.threads);
  run_id_ = w.run_id();
  registered_ = true;
  backoff_ms_ = 100;
  RequestWork(kUnitsPerThread * o_.threads - in_flight_);
}

void Worker::HandleUnit(wire::WorkUnit& unit) {
  if (unit.has_data()) {
    if (auto err = ValidateGenerationData(unit.data(), *config_)) {
      rejects_.Add(proto::Reject::kInvalid);
      spdlog::warn("dropped a work unit: {}", *err);
      return RequestWork(1);
    }
    snapshot_ = std::make_shared<const PolicySnapshot>(SnapshotFromWire(unit.data()));
    unit.clear_data();
  }
  if (!snapshot_ || snapshot_->generation != unit.generation()) {
    rejects_.Add(proto::Reject::kInvalid);
    spdlog::warn("dropped a unit of generation {} that came without its data", unit.generation());
    return RequestWork(1);
  }
  ++in_flight_;
  pool_->Push(Job{std::move(unit), snapshot_});
}

bool Worker::HandleMessage(proto::RawMessage& m) {
  wire::Header h;
  if (auto rej = proto::DecodeHeader(m.header, limits_, "", &h)) {
    rejects_.Add(rej->kind);
    spdlog::warn("dropped a message from the coordinator: {}", rej->message);
    if (rej->kind == proto::Reject::kWrongVersion) {
      spdlog::error("{}", rej->message);
      return false;
    }
    return true;
  }
  last_heard_ms_ = last_contact_ms_ = NowMs();
  reconnect_at_ms_ = 0;
  switch (h.kind()) {
    case wire::WELCOME: {
      wire::Welcome w;
      if (auto rej = proto::DecodeBody(m.body, limits_, &w)) break;
      HandleWelcome(w);
      break;
    }
    case wire::WORK_UNIT: {
      wire::WorkUnit u;
      if (auto rej = proto::DecodeBody(m.body, limits_, &u)) break;
      if (registered_ && h.run_id() == run_id_) HandleUnit(u);
      break;
    }
    case wire::HEARTBEAT:
      break;
    case wire::REJECT: {
      wire::Reject r;
      (void)proto::DecodeBody(m.body, limits_, &r);
      if (r.fatal()) {
        spdlog::error("the coordinator refuses this worker: {}", r.reason());
        refused_ = true;
        return false;
      }
      spdlog::warn("coordinator refused a message ({}); registering again", r.reason());
      wire::Hello hello;
      hello.set_worker_name(o_.name);
      registered_ = false;
      Send(wire::HELLO, hello);
      break;
    }
    case wire::BYE:
      spdlog::info("coordinator says the run is over; {} unit(s) done", units_done_);
      return false;
    default:
      rejects_.Add(proto::Reject::kUnexpected);
      break;
  }
  return true;
}

int Worker::Run() {
  g_stop.store(false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  last_contact_ms_ = NowMs();
  Connect();
  spdlog::info("worker {} connecting to {}", o_.name, o_.connect);
  while (!g_stop.load()) {
    zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0}};
    proto::PollIn(items[0], 5);
    proto::RawMessage m;
    for (;;) {
      m = proto::RawMessage{};
      const auto st = proto::Receive(*socket_, false, &m);
      if (st == proto::RecvStatus::kNone) break;
      if (st == proto::RecvStatus::kBadFrames) {
        rejects_.Add(proto::Reject::kTruncated);
        continue;
      }
      if (!HandleMessage(m)) return refused_ ? 2 : 0;
    }
    if (pool_) {
      int dropped = 0;
      auto results = pool_->TakeResults(&dropped);
      in_flight_ -= dropped;
      if (registered_ && dropped > 0) RequestWork(dropped);
      for (auto& r : results) {
        --in_flight_;
        ++units_done_;
        Send(wire::UNIT_RESULT, r);
        if (registered_) RequestWork(1);
      }
    }
    const int64_t now = NowMs();
    const int64_t hb = config_ ? config_->heartbeat_ms : 1000;
    if (now - last_sent_ms_ >= hb) Send(wire::HEARTBEAT, wire::Heartbeat{});
    if (reconnect_at_ms_ == 0 && now - last_heard_ms_ > 3 * hb) {
      if (o_.give_up_after_ms > 0 && now - last_contact_ms_ > o_.give_up_after_ms) {
        spdlog::error("no coordinator at {} for {} ms: giving up{}", o_.connect,
                      now - last_contact_ms_, CurveHint());
        return 1;
      }
      // Half to all of the back-off, so that workers that lost the same
      // coordinator do not all come back in the same millisecond.
      const int64_t delay =
          backoff_ms_ / 2 +
          static_cast<int64_t>(rng_() % static_cast<uint32_t>(backoff_ms_ / 2 + 1));
      spdlog::warn("coordinator at {} silent for {} ms: reconnecting in {} ms{}", o_.connect,
                   now - last_heard_ms_, delay, CurveHint());
      reconnect_at_ms_ = now + delay;
    }
    // The loop keeps polling while it waits: if the old socket gets through
    // (ZeroMQ reconnects it by itself), the new one is not needed.
    if (reconnect_at_ms_ != 0 && now >= reconnect_at_ms_) {
      reconnect_at_ms_ = 0;
      backoff_ms_ = std::min(backoff_ms_ * 2, o_.max_backoff_ms);
      Connect();
    }
  }
  if (socket_) Send(wire::BYE, wire::Bye{});
  return 0;
}

}  // namespace

int RunEsWorker(const WorkerOptions& options) {
  Worker w(options);
  return w.Run();
}

}  // namespace strider::worker
