#include "bench/load_bench.h"

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "bench/child_process.h"
#include "bench/median.h"
#include "common/es_seeds.h"
#include "common/mlp.h"
#include "common/policy_shape.h"
#include "proto/codec.h"
#include "proto/transport.h"

namespace strider::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int64_t NowMs() { return SteadyMs(); }

// What the simulated workers of one thread counted.
struct SimCounts {
  uint64_t messages_in = 0, messages_out = 0, units = 0, results = 0, refused = 0;
};

// A valid result for `u`, cheap and deterministic: returns in [-100, 100)
// and 100..163 steps per episode hashed from (generation, pair, sign), and
// observation sums of that many observations of mean 0.1, variance 0.01.
wire::UnitResult SyntheticResult(const wire::WorkUnit& u) {
  wire::UnitResult r;
  r.set_generation(u.generation());
  r.set_unit_id(u.unit_id());
  const int per_item = u.kind() == wire::TRAIN ? 2 : 1;
  uint64_t steps = 0;
  for (uint32_t item : u.items()) {
    for (int s = 0; s < per_item; ++s) {
      const uint64_t h = common::SplitMix64((u.generation() << 32) ^ (uint64_t{item} << 1) ^
                                            static_cast<uint64_t>(s));
      auto* o = r.add_outcomes();
      o->set_ret(static_cast<double>(h % 20000) / 100.0 - 100.0);
      o->set_steps(100 + static_cast<uint32_t>((h >> 32) % 64));
      steps += o->steps();
    }
  }
  if (u.kind() == wire::TRAIN) {
    auto* st = r.mutable_obs_stats();
    const double n = static_cast<double>(steps);
    for (int k = 0; k < common::kPolicyObsSize; ++k) {
      st->add_sum(0.1 * n);
      st->add_sumsq(0.02 * n);
    }
    st->set_count(n);
  }
  return r;
}

// One simulated worker's connection.
class SimWorker {
 public:
  SimWorker(zmq::context_t& ctx, const std::string& endpoint, int index)
      : socket_(ctx, zmq::socket_type::dealer), index_(index) {
    proto::ConfigureSocket(socket_, limits_);
    socket_.connect(endpoint);
    Hello();
  }
  zmq::socket_t& socket() { return socket_; }
  bool done() const { return done_; }

  void Drain(SimCounts* n) {
    proto::RawMessage m;
    for (;;) {
      m = proto::RawMessage{};
      const proto::RecvStatus st = proto::Receive(socket_, false, &m);
      if (st == proto::RecvStatus::kNone) return;
      ++n->messages_in;
      if (st != proto::RecvStatus::kOk) continue;
      Handle(m, n);
    }
  }
  void MaybeHeartbeat(int64_t now, SimCounts* n) {
    // Only once registered: a header without the run id would be refused.
    if (!done_ && !run_id_.empty() && now - last_sent_ms_ >= 500) {
      Send(wire::HEARTBEAT, wire::Heartbeat{}, n);
    }
  }

 private:
  template <typename M>
  void Send(wire::Kind kind, const M& body, SimCounts* n) {
    proto::Send(socket_, nullptr, proto::MakeHeader(kind, run_id_, ++seq_), body);
    last_sent_ms_ = NowMs();
    if (n != nullptr) ++n->messages_out;
  }
  void Hello(SimCounts* n = nullptr) {
    wire::Hello hello;
    hello.set_worker_name("sim-" + std::to_string(index_));
    Send(wire::HELLO, hello, n);
  }
  void Handle(const proto::RawMessage& m, SimCounts* n) {
    wire::Header h;
    if (!proto::DecodeHeader(m.header, limits_, "", &h).ok()) return;
    switch (h.kind()) {
      case wire::WELCOME:
        run_id_ = h.run_id();
        for (int k = 0; k < 2; ++k) Send(wire::WORK_REQUEST, wire::WorkRequest{}, n);
        break;
      case wire::WORK_UNIT: {
        wire::WorkUnit u;
        if (!proto::DecodeBody(m.body, limits_, &u).ok()) return;
        ++n->units;
        Send(wire::UNIT_RESULT, SyntheticResult(u), n);
        ++n->results;
        Send(wire::WORK_REQUEST, wire::WorkRequest{}, n);
        break;
      }
      case wire::REJECT:
        ++n->refused;
        Hello(n);
        break;
      case wire::BYE:
        done_ = true;
        break;
      default:
        break;
    }
  }

  proto::WireLimits limits_;
  zmq::socket_t socket_;
  int index_;
  std::string run_id_;
  uint64_t seq_ = 0;
  int64_t last_sent_ms_ = 0;
  bool done_ = false;
};

// Serves workers first, first + step, ... until each has had its BYE or
// `stop` is set.
void ServeSims(const std::string& endpoint, int first, int step, int total,
               const std::atomic<bool>& stop, SimCounts* counts) {
  zmq::context_t ctx(1);
  std::vector<std::unique_ptr<SimWorker>> sims;
  for (int k = first; k < total; k += step) {
    sims.push_back(std::make_unique<SimWorker>(ctx, endpoint, k));
  }
  std::vector<zmq::pollitem_t> items;
  for (auto& s : sims) items.push_back({s->socket().handle(), 0, ZMQ_POLLIN, 0});
  while (!stop.load()) {
    try {
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(5));
    } catch (const zmq::error_t&) {
      // EINTR: poll again
    }
    bool all_done = true;
    const int64_t now = NowMs();
    for (size_t k = 0; k < sims.size(); ++k) {
      if (items[k].revents & ZMQ_POLLIN) sims[k]->Drain(counts);
      sims[k]->MaybeHeartbeat(now, counts);
      all_done = all_done && sims[k]->done();
    }
    if (all_done) return;
  }
}

// The coordinator's rows: medians, totals, and what was dropped.
void ReadMetrics(const std::string& run_dir, LoadBenchReport* r) {
  std::ifstream in(run_dir + "/metrics.jsonl");
  std::string line;
  std::vector<double> busy, wall, bytes_in, bytes_out;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    ++r->generations_completed;
    busy.push_back(j.value("coordinator_busy_seconds", 0.0));
    wall.push_back(j.value("generation_seconds", 0.0));
    bytes_in.push_back(j.value("bytes_in", 0.0));
    bytes_out.push_back(j.value("bytes_out", 0.0));
    r->units_sent +=
        static_cast<uint64_t>(r->units_per_generation) + j.value("units_backed_up", uint64_t{0});
    r->reassigned += j.value("units_reassigned", uint64_t{0});
    r->late_copies = j.value("late_backup_results", uint64_t{0});  // cumulative
    uint64_t rejected = 0;
    if (j.contains("rejected") && j["rejected"].is_object()) {
      for (const auto& [kind, n] : j["rejected"].items()) rejected += n.get<uint64_t>();
    }
    r->rejected = rejected;  // cumulative
  }
  r->busy_seconds_median = Median(busy);
  r->generation_seconds_median = Median(wall);
  r->bytes_in_median = Median(bytes_in);
  r->bytes_out_median = Median(bytes_out);
}

void FindProblems(const LoadBenchOptions& o, LoadBenchReport* r) {
  auto problem = [r](const std::string& p) { r->problems.push_back(p); };
  if (r->coordinator_exit != 0)
    problem("the coordinator exited with " + std::to_string(r->coordinator_exit));
  if (r->generations_completed != o.generations) {
    problem(std::to_string(r->generations_completed) + " of " + std::to_string(o.generations) +
            " generations completed");
  }
  if (r->units_received != r->units_sent) {
    problem(std::to_string(r->units_sent) + " work units sent, " +
            std::to_string(r->units_received) + " received");
  }
  if (r->results_sent != r->units_received) problem("a received unit was not answered");
  if (r->rejected != 0) problem(std::to_string(r->rejected) + " messages rejected");
  if (r->reassigned != 0) problem(std::to_string(r->reassigned) + " units reassigned");
  if (r->refused_by_coordinator != 0) problem("the coordinator refused simulated workers");
}

}  // namespace

StatusOr<LoadBenchReport> RunLoadBench(const LoadBenchOptions& o) {
  LoadBenchReport r;
  std::vector<int> hidden = o.hidden;
  common::MlpShape shape;
  shape.input = common::kPolicyObsSize;
  shape.hidden = hidden;
  shape.output = common::kPolicyActionSize;
  r.num_params = common::Mlp(shape).num_params();
  const int pairs = o.population / 2;
  r.units_per_generation = (pairs + o.pairs_per_unit - 1) / o.pairs_per_unit;

  std::error_code ec;
  fs::remove_all(o.run_dir, ec);
  fs::create_directories(o.run_dir, ec);
  if (ec) return Status::Error("cannot create " + o.run_dir + ": " + ec.message());
  const std::string toml = o.run_dir + "/bench.toml";
  {
    std::ofstream t(toml);
    t << "population = " << o.population << "\npairs_per_unit = " << o.pairs_per_unit
      << "\ngenerations = " << o.generations
      << "\neval_every = 0\ncheckpoint_every = " << std::max(1, o.generations) << "\nhidden = [";
    for (size_t k = 0; k < hidden.size(); ++k) t << (k ? ", " : "") << hidden[k];
    t << "]\n";
  }
  const pid_t pid = Spawn({o.strider_binary, "coordinator", "--bind", "tcp://127.0.0.1:*", "--out",
                           o.run_dir, "--config", toml, "--quiet"},
                          o.run_dir + "/coordinator.log");
  if (pid <= 0) return Status::Error("cannot start " + o.strider_binary);
  const int64_t deadline = NowMs() + 1000LL * o.timeout_seconds;
  const std::string endpoint = WaitForEndpoint(o.run_dir + "/endpoint", pid, deadline);
  if (endpoint.empty()) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return Status::Error("the coordinator wrote no endpoint or exited at start; see " + o.run_dir +
                         "/coordinator.log");
  }

  std::atomic<bool> stop{false};
  const int threads = std::max(1, std::min(o.threads, o.workers));
  std::vector<SimCounts> counts(static_cast<size_t>(threads));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back(ServeSims, endpoint, t, threads, o.workers, std::cref(stop), &counts[t]);
  }
  // Waits for the coordinator with its resource usage (peak RSS).
  const ChildExit exit = WaitChild(pid, deadline);
  if (exit.timed_out) {
    r.problems.push_back("the coordinator did not finish within " +
                         std::to_string(o.timeout_seconds) + " s");
  }
  r.coordinator_exit = exit.code;
  r.peak_rss_kb = exit.peak_rss_kb;
  // Simulated workers leave on their BYE; give stragglers a moment.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop.store(true);
  for (auto& t : pool) t.join();

  uint64_t in = 0, out = 0;
  for (const SimCounts& c : counts) {
    in += c.messages_in, out += c.messages_out;
    r.units_received += c.units, r.results_sent += c.results;
    r.refused_by_coordinator += c.refused;
  }
  ReadMetrics(o.run_dir, &r);
  const double g = std::max(1, r.generations_completed);
  r.messages_in_per_generation = static_cast<double>(out) / g;  // into the coordinator
  r.messages_out_per_generation = static_cast<double>(in) / g;
  FindProblems(o, &r);
  return r;
}

}  // namespace strider::bench
