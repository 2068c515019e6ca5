#include "bench/hoard_bench.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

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
#include "proto/codec.h"
#include "proto/transport.h"
#include "run/run_files.h"

namespace strider::bench {
namespace {

namespace fs = std::filesystem;

// One hoarding peer's connection: registers, asks for units, keeps its
// connection alive with heartbeats, never answers.
class Hoarder {
 public:
  Hoarder(zmq::context_t& ctx, const std::string& endpoint, int index, int units)
      : socket_(ctx, zmq::socket_type::dealer), index_(index), units_(units) {
    proto::ConfigureSocket(socket_, limits_);
    socket_.connect(endpoint);
    Hello();
  }
  zmq::socket_t& socket() { return socket_; }
  bool registered() const { return !run_id_.empty(); }
  bool done() const { return done_; }
  uint64_t units() const { return units_got_; }

  void Drain() {
    for (;;) {
      proto::RawMessage m;
      const proto::RecvStatus st = proto::Receive(socket_, false, &m, /*split_body=*/true);
      if (st == proto::RecvStatus::kNone) return;
      wire::Header h;
      if (st != proto::RecvStatus::kOk || !proto::DecodeHeader(m.header, limits_, "", &h).ok())
        continue;
      if (h.kind() == wire::WELCOME && run_id_.empty()) {
        run_id_ = h.run_id();
        for (int k = 0; k < units_; ++k) Send(wire::WORK_REQUEST, wire::WorkRequest{});
      } else if (h.kind() == wire::WORK_UNIT) {
        ++units_got_;  // and never a result
      } else if (h.kind() == wire::REJECT) {
        run_id_.clear();
        Hello();
      } else if (h.kind() == wire::BYE) {
        done_ = true;
      }
    }
  }
  // As often as a real worker does (the coordinator's default 1 s): the
  // harness's own load stays that of idle peers.
  void MaybeHeartbeat(int64_t now) {
    if (!done_ && registered() && now - last_sent_ms_ >= 1000) {
      Send(wire::HEARTBEAT, wire::Heartbeat{});
    }
  }

 private:
  void Send(wire::Kind kind, const google::protobuf::MessageLite& body) {
    proto::Send(socket_, nullptr, proto::MakeHeader(kind, run_id_, ++seq_), body);
    last_sent_ms_ = SteadyMs();
  }
  void Hello() {
    wire::Hello hello;
    hello.set_worker_name("hoarder-" + std::to_string(index_));
    Send(wire::HELLO, hello);
  }

  proto::WireLimits limits_;
  zmq::socket_t socket_;
  int index_, units_;
  std::string run_id_;
  uint64_t seq_ = 0, units_got_ = 0;
  int64_t last_sent_ms_ = 0;
  bool done_ = false;
};

struct HoarderCounts {
  std::atomic<int> registered{0};
  std::atomic<uint64_t> units{0};
};

// Serves hoarders first, first + step, ... until `stop`.
void ServeHoarders(const std::string& endpoint, int first, int step, const HoardBenchOptions& o,
                   const std::atomic<bool>& stop, HoarderCounts* counts) {
  zmq::context_t ctx(1);
  ctx.set(zmq::ctxopt::max_sockets, o.hoarders + 64);
  std::vector<std::unique_ptr<Hoarder>> hoarders;
  for (int k = first; k < o.hoarders; k += step) {
    hoarders.push_back(std::make_unique<Hoarder>(ctx, endpoint, k, o.units_each));
  }
  std::vector<zmq::pollitem_t> items;
  for (auto& h : hoarders) items.push_back({h->socket().handle(), 0, ZMQ_POLLIN, 0});
  std::vector<bool> counted(hoarders.size(), false);
  while (!stop.load()) {
    try {
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(100));
    } catch (const zmq::error_t&) {
      // EINTR: poll again
    }
    const int64_t now = SteadyMs();
    for (size_t k = 0; k < hoarders.size(); ++k) {
      if (items[k].revents & ZMQ_POLLIN) hoarders[k]->Drain();
      hoarders[k]->MaybeHeartbeat(now);
      if (!counted[k] && hoarders[k]->registered()) {
        counted[k] = true;
        counts->registered.fetch_add(1);
      }
    }
  }
  uint64_t units = 0;
  for (const auto& h : hoarders) units += h->units();
  counts->units.fetch_add(units);
}

// The last metrics row's peer counts.
void ReadPeers(const std::string& dir, HoardRun* run) {
  std::ifstream in(dir + "/metrics.jsonl");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  const auto j = nlohmann::json::parse(last, nullptr, false);
  if (j.is_discarded() || !j.contains("peers") || !j["peers"].is_object()) return;
  run->misses = j["peers"].value("misses", uint64_t{0});
  run->no_room = j["peers"].value("no_room", 0);
}

StatusOr<HoardRun> RunOnce(const HoardBenchOptions& o, const std::string& dir, int hoarders) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) return Status::FileError(ec, "cannot create " + dir + ": " + ec.message());
  const std::string toml = dir + "/bench.toml";
  {
    std::ofstream t(toml);
    t << "population = " << o.population << "\ngenerations = " << o.generations
      << "\nseed = " << o.seed
      << "\neval_every = 0\ncheckpoint_every = " << std::max(1, o.generations) << "\n";
  }
  const int64_t deadline = SteadyMs() + 1000LL * o.timeout_seconds;
  const pid_t coordinator = Spawn({o.strider_binary, "coordinator", "--bind", "tcp://127.0.0.1:*",
                                   "--out", dir, "--config", toml, "--quiet"},
                                  dir + "/coordinator.log");
  if (coordinator <= 0) return Status::IoError("cannot start " + o.strider_binary);
  const std::string endpoint = WaitForEndpoint(dir + "/endpoint", coordinator, deadline);
  if (endpoint.empty()) {
    kill(coordinator, SIGKILL);
    waitpid(coordinator, nullptr, 0);
    return Status::NotFound("the coordinator wrote no endpoint; see " + dir + "/coordinator.log");
  }
  HoardRun run;
  std::atomic<bool> stop{false};
  HoarderCounts counts;
  HoardBenchOptions ho = o;
  ho.hoarders = hoarders;
  const int threads = hoarders > 0 ? std::max(1, std::min(o.threads, hoarders)) : 0;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back(ServeHoarders, endpoint, t, threads, std::cref(ho), std::cref(stop), &counts);
  }
  while (counts.registered.load() < hoarders && SteadyMs() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The hoarders' requests are in before the first honest worker says HELLO.
  std::this_thread::sleep_for(std::chrono::milliseconds(hoarders > 0 ? 200 : 0));
  run.hoarders_registered = counts.registered.load();
  const int64_t start = SteadyMs();
  std::vector<pid_t> workers;
  for (int k = 0; k < o.honest_workers; ++k) {
    workers.push_back(Spawn({o.strider_binary, "worker", "--connect", endpoint, "--name",
                             "honest-" + std::to_string(k)},
                            dir + "/worker-" + std::to_string(k) + ".log"));
  }
  const ChildExit exit = WaitChild(coordinator, deadline);
  run.seconds = 1e-3 * static_cast<double>(SteadyMs() - start);
  run.exit = exit.code;
  run.peak_rss_kb = exit.peak_rss_kb;
  for (pid_t w : workers) {
    if (w > 0) WaitChild(w, SteadyMs() + 10000);  // they leave on the coordinator's BYE
  }
  stop.store(true);
  for (auto& t : pool) t.join();
  run.units_to_hoarders = counts.units.load();
  auto ckpt = run::LoadCheckpoint(dir);
  if (ckpt.ok()) {
    run.params.assign(reinterpret_cast<const char*>(ckpt->params().data()),
                      sizeof(float) * static_cast<size_t>(ckpt->params_size()));
  }
  ReadPeers(dir, &run);
  return run;
}

}  // namespace

StatusOr<HoardBenchReport> RunHoardBench(const HoardBenchOptions& o) {
  // Each hoarder is a TCP connection here and in the coordinator (which
  // inherits this limit): raise the soft limit on open files to the hard one.
  struct rlimit nofile {};
  if (getrlimit(RLIMIT_NOFILE, &nofile) == 0 && nofile.rlim_cur < nofile.rlim_max) {
    nofile.rlim_cur = nofile.rlim_max;
    setrlimit(RLIMIT_NOFILE, &nofile);
  }
  HoardBenchReport r;
  std::vector<double> clean_s, hoarded_s, clean_rss, hoarded_rss;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    for (const bool hoarded : {false, true}) {
      const std::string dir = o.run_dir + (hoarded ? "/hoarded-" : "/clean-") + std::to_string(rep);
      auto run = RunOnce(o, dir, hoarded ? o.hoarders : 0);
      if (!run.ok()) return run.status();
      if (run->exit != 0) {
        r.problems.push_back("the coordinator of " + dir + " exited with " +
                             std::to_string(run->exit));
      }
      if (run->params.empty()) r.problems.push_back(dir + " has no final checkpoint");
      (hoarded ? hoarded_s : clean_s).push_back(run->seconds);
      (hoarded ? hoarded_rss : clean_rss).push_back(static_cast<double>(run->peak_rss_kb) / 1024);
      (hoarded ? r.hoarded : r.clean).push_back(std::move(*run));
    }
  }
  r.identical = !r.clean.empty();
  for (const HoardRun& h : r.hoarded) r.identical = r.identical && h.params == r.clean[0].params;
  if (!r.identical) r.problems.push_back("the final parameters differ from the clean run's");
  for (const HoardRun& h : r.hoarded) {
    if (h.hoarders_registered != o.hoarders) {
      r.problems.push_back(std::to_string(h.hoarders_registered) + " of " +
                           std::to_string(o.hoarders) + " hoarders registered");
    }
  }
  r.clean_seconds = Median(clean_s);
  r.hoarded_seconds = Median(hoarded_s);
  r.clean_rss_mb = Median(clean_rss);
  r.hoarded_rss_mb = Median(hoarded_rss);
  return r;
}

}  // namespace strider::bench
