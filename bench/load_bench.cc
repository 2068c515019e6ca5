#include "bench/load_bench.h"

#include <signal.h>
#include <sys/epoll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "bench/child_process.h"
#include "bench/median.h"
#include "common/es_seeds.h"
#include "common/mlp.h"
#include "common/policy_spec.h"
#include "proto/codec.h"
#include "proto/descriptor_limit.h"
#include "proto/transport.h"

namespace strider::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int64_t NowMs() { return SteadyMs(); }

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

// A simulated worker beats as a real one does (worker/server_link.cc), after
// a heartbeat interval (the config's default) with nothing sent: twice as
// often, ten thousand of them sent the coordinator 20,000 messages a second.
constexpr int64_t kHeartbeatMs = 1000;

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
      const proto::RecvStatus st = proto::Receive(socket_, false, &m, /*split_body=*/true);
      if (st == proto::RecvStatus::kNone) return;
      ++n->messages_in;
      if (st != proto::RecvStatus::kOk) continue;
      Handle(m, n);
    }
  }
  // True if it sent one.
  bool MaybeHeartbeat(int64_t now, SimCounts* n) {
    // Only once registered: a header without the run id would be refused.
    if (!done_ && !run_id_.empty() && now - last_sent_ms_ >= kHeartbeatMs) {
      Send(wire::HEARTBEAT, wire::Heartbeat{}, n);
      return true;
    }
    return false;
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
      case wire::REJECT: {
        ++n->refused;
        wire::Reject r;
        if (proto::DecodeBody(m.body, limits_, &r).ok() && r.fatal()) {
          done_ = true;  // as a worker does: a fatal refusal ends it
          break;
        }
        Hello(n);
        break;
      }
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

// Serves workers first, first + step, ... (below end) until each has had
// its BYE or `stop` is set. A socket error (a limit: descriptors, sockets)
// stops this thread with counts->error set, and calls on_error.
void ServeSims(const std::string& endpoint, int first, int step, int end,
               const std::atomic<bool>& stop, SimCounts* counts,
               const std::function<void()>& on_error) {
  try {
    zmq::context_t ctx(1);
    // ZeroMQ's default of 1023 sockets a context is what stopped 5,000
    // workers on 4 threads: room for this thread's.
    ctx.set(zmq::ctxopt::max_sockets, (end - first) / step + 64);
    std::vector<std::unique_ptr<SimWorker>> sims;
    // One epoll set over the sockets' ZMQ_FDs: a wait is one system call,
    // and only the sockets it names are drained (zmq::poll asked every
    // socket, a system call each, on every turn: with thousands of them the
    // simulator took the cores from the coordinator it measures). A socket's
    // ZMQ_FD only says that something changed, so each is drained until
    // nothing is left, and drained again after any send outside a drain.
    const int ep = epoll_create1(EPOLL_CLOEXEC);
    if (ep < 0) throw zmq::error_t();
    struct CloseEp {
      int fd;
      ~CloseEp() { close(fd); }
    } close_ep{ep};
    std::vector<epoll_event> ready(256);
    int next = first;
    int64_t walked_ms = 0;
    while (!stop.load()) {
      // Connect 100 more a round, so that those connected already keep
      // answering and beating while thousands connect.
      for (int k = 0; k < 100 && next < end; ++k, next += step) {
        sims.push_back(std::make_unique<SimWorker>(ctx, endpoint, next));
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.u64 = sims.size() - 1;
        const int fd = sims.back()->socket().get(zmq::sockopt::fd);
        if (epoll_ctl(ep, EPOLL_CTL_ADD, fd, &ev) != 0) throw zmq::error_t();
        sims.back()->Drain(counts);
      }
      const int n = epoll_wait(ep, ready.data(), static_cast<int>(ready.size()), 5);
      if (n < 0 && errno != EINTR) throw zmq::error_t();
      for (int k = 0; k < n; ++k) sims[ready[k].data.u64]->Drain(counts);
      // Heartbeats, and the end, every 50 ms: a walk over every socket.
      const int64_t now = NowMs();
      if (now - walked_ms < 50) continue;
      walked_ms = now;
      bool all_done = true;
      for (auto& sim : sims) {
        if (sim->MaybeHeartbeat(now, counts)) sim->Drain(counts);
        all_done = all_done && sim->done();
      }
      if (all_done && next >= end) return;
    }
  } catch (const zmq::error_t& e) {
    rlimit l{};
    getrlimit(RLIMIT_NOFILE, &l);
    counts->error = std::string("simulated workers ") + std::to_string(first) + ".. in process " +
                    std::to_string(getpid()) + " hit a limit: " + e.what() + " (open-file limit " +
                    std::to_string(l.rlim_cur) +
                    "); lower --workers or --sims-per-process, or raise the hard limit "
                    "(`ulimit -Hn` as root, LimitNOFILE)";
    if (on_error) on_error();
  }
}

// Runs the simulated workers [first, end) on `threads` threads.
SimCounts ServeOnThreads(const std::string& endpoint, int first, int end, int threads,
                         const std::atomic<bool>& stop, const std::function<void()>& on_error) {
  threads = std::max(1, std::min(threads, end - first));
  std::vector<SimCounts> counts(static_cast<size_t>(threads));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back(ServeSims, endpoint, first + t, threads, end, std::cref(stop), &counts[t],
                      on_error);
  }
  for (auto& t : pool) t.join();
  SimCounts all;
  for (const SimCounts& c : counts) all.Add(c);
  return all;
}

// The coordinator's rows: medians, totals, and what was dropped.
// The medians are over the generations run with every simulated worker
// connected from start to end (the row before and the row itself count
// `workers`; the coordinator waits for them all before the first one, with
// --wait-workers), so that one presumed dead and back does not skew them.
// If there is no such generation, over all of them (full_generations 0).
void ReadMetrics(const std::string& run_dir, int workers, LoadBenchReport* r) {
  std::ifstream in(run_dir + "/metrics.jsonl");
  std::string line;
  std::vector<double> busy, cpu, wall, bytes_in, bytes_out;
  std::vector<double> full_busy, full_cpu, full_wall, full_in, full_out;
  int before = workers;  // connected at the end of the row before (at the start: all)
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    ++r->generations_completed;
    busy.push_back(j.value("coordinator_busy_seconds", 0.0));
    cpu.push_back(j.value("coordinator_cpu_seconds", 0.0));
    wall.push_back(j.value("generation_seconds", 0.0));
    bytes_in.push_back(j.value("bytes_in", 0.0));
    bytes_out.push_back(j.value("bytes_out", 0.0));
    const int now = j.value("workers", 0);
    r->most_workers = std::max(r->most_workers, now);
    if (before >= workers && now >= workers) {
      ++r->full_generations;
      full_busy.push_back(busy.back());
      full_cpu.push_back(cpu.back());
      full_wall.push_back(wall.back());
      full_in.push_back(bytes_in.back());
      full_out.push_back(bytes_out.back());
    }
    before = now;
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
  if (r->full_generations > 0) {
    busy.swap(full_busy);
    cpu.swap(full_cpu);
    wall.swap(full_wall);
    bytes_in.swap(full_in);
    bytes_out.swap(full_out);
  }
  r->busy_seconds_median = Median(busy);
  r->loop_cpu_seconds_median = Median(cpu);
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

// `o.relays` relay processes for the coordinator `coordinator` (its run
// folder's relay-endpoint), each on a loopback port of its own: their
// endpoints, and their pids in *pids (also on failure, to kill).
StatusOr<std::vector<std::string>> StartRelays(const LoadBenchOptions& o, pid_t coordinator,
                                               int64_t deadline, std::vector<pid_t>* pids) {
  const std::string upstream =
      WaitForEndpoint(o.run_dir + "/relay-endpoint", coordinator, deadline);
  if (upstream.empty()) {
    return Status::NotFound("the coordinator wrote no relay endpoint; see " + o.run_dir +
                            "/coordinator.log");
  }
  std::vector<std::string> endpoints;
  for (int k = 0; k < o.relays; ++k) {
    const std::string file = o.run_dir + "/relay-" + std::to_string(k) + ".endpoint";
    const std::string log = o.run_dir + "/relay-" + std::to_string(k) + ".log";
    const pid_t p = Spawn({o.strider_binary, "relay", "--connect", upstream, "--bind",
                           "tcp://127.0.0.1:*", "--endpoint-file", file},
                          log);
    if (p <= 0) return Status::IoError("cannot start relay " + std::to_string(k));
    pids->push_back(p);
    endpoints.push_back(WaitForEndpoint(file, p, deadline));
    if (endpoints.back().empty()) {
      return Status::NotFound("relay " + std::to_string(k) + " wrote no endpoint; see " + log);
    }
  }
  return endpoints;
}

// Reads each relay's peak memory, then stops it (SIGTERM, then SIGKILL after
// 5 s): the largest peak, in kB.
long StopRelays(const std::vector<pid_t>& pids) {
  long peak = 0;
  for (pid_t p : pids) peak = std::max(peak, VmHwmKb(p));
  for (pid_t p : pids) kill(p, SIGTERM);
  for (pid_t p : pids) (void)WaitChild(p, SteadyMs() + 5000);  // kills it past that
  return peak;
}

void NoteExit(const LoadBenchOptions& o, const ChildExit& exit, LoadBenchReport* r) {
  if (exit.timed_out) {
    r->problems.push_back("the coordinator did not finish within " +
                          std::to_string(o.timeout_seconds) + " s");
  }
  r->coordinator_exit = exit.code;
  r->peak_rss_kb = exit.peak_rss_kb;
  r->cpu_seconds = exit.cpu_seconds;
}

// The simulated workers spread over `strider bench load-sim` children of at
// most `per_process` each, while the coordinator `coordinator` runs; a child
// that fails stops the coordinator at once. Once it has exited, children
// still running get 3 s to see their BYE, then SIGTERM (they write what they
// counted), then 2 s more before SIGKILL.
StatusOr<SimCounts> RunSimProcesses(const LoadBenchOptions& o,
                                    const std::vector<std::string>& endpoints, int per_process,
                                    pid_t coordinator, int64_t deadline, LoadBenchReport* r) {
  // At least one simulator process per endpoint (per relay), each on one.
  const int n =
      std::max((o.workers + per_process - 1) / per_process, static_cast<int>(endpoints.size()));
  const int threads = std::max(1, o.threads / n);
  std::vector<pid_t> kids;
  std::vector<std::string> outs, logs;
  for (int k = 0; k < n; ++k) {
    const int first = static_cast<int>(int64_t{k} * o.workers / n);
    const int end = static_cast<int>(int64_t{k + 1} * o.workers / n);
    outs.push_back(o.run_dir + "/sim-" + std::to_string(k) + ".json");
    logs.push_back(o.run_dir + "/sim-" + std::to_string(k) + ".log");
    const std::string& endpoint = endpoints[static_cast<size_t>(k) % endpoints.size()];
    const pid_t kid = Spawn({o.strider_binary, "bench", "load-sim", "--endpoint", endpoint,
                             "--first", std::to_string(first), "--count",
                             std::to_string(end - first), "--threads", std::to_string(threads),
                             "--timeout", std::to_string(o.timeout_seconds), "--out", outs.back()},
                            logs.back());
    if (kid <= 0) {
      for (pid_t p : kids) kill(p, SIGKILL), waitpid(p, nullptr, 0);
      kill(coordinator, SIGKILL);
      waitpid(coordinator, nullptr, 0);
      return Status::IoError("cannot start simulator process " + std::to_string(k) + " (" +
                             o.strider_binary +
                             " bench load-sim): the process limit (`ulimit -u`)?");
    }
    kids.push_back(kid);
  }
  r->sim_processes = n;
  std::atomic<bool> coordinator_done{false};
  std::atomic<int64_t> grace_until{0};
  std::vector<int> codes(kids.size(), -2);  // -2: running
  std::thread watch([&] {
    size_t left = kids.size();
    bool termed = false;
    while (left > 0) {
      for (size_t k = 0; k < kids.size(); ++k) {
        int st = 0;
        if (codes[k] != -2 || waitpid(kids[k], &st, WNOHANG) != kids[k]) continue;
        codes[k] = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        --left;
        if (codes[k] != 0 && !coordinator_done.load()) kill(coordinator, SIGKILL);
      }
      const int64_t g = grace_until.load();
      if (coordinator_done.load() && g > 0 && NowMs() > g) {
        for (size_t k = 0; k < kids.size(); ++k) {
          if (codes[k] == -2) kill(kids[k], termed ? SIGKILL : SIGTERM);
        }
        grace_until.store(NowMs() + 2000);
        termed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const ChildExit exit = WaitChild(coordinator, deadline);
  NoteExit(o, exit, r);
  grace_until.store(NowMs() + 3000);
  coordinator_done.store(true);
  watch.join();
  SimCounts all;
  for (size_t k = 0; k < kids.size(); ++k) {
    SimCounts c;
    if (!ParseSimCounts(ReadTrimmed(outs[k]), &c)) {
      if (all.error.empty()) {
        all.error = "simulator process " + std::to_string(k) + " exited with " +
                    std::to_string(codes[k]) + " and wrote no counts; see " + logs[k];
      }
      continue;
    }
    all.Add(c);
  }
  return all;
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
  if (ec) return Status::FileError(ec, "cannot create " + o.run_dir + ": " + ec.message());
  const std::string toml = o.run_dir + "/bench.toml";
  {
    std::ofstream t(toml);
    t << "population = " << o.population << "\npairs_per_unit = " << o.pairs_per_unit
      << "\ngenerations = " << o.generations
      << "\neval_every = 0\ncheckpoint_every = " << std::max(1, o.generations) << "\nhidden = [";
    for (size_t k = 0; k < hidden.size(); ++k) t << (k ? ", " : "") << hidden[k];
    t << "]\n";
  }
  // The coordinator (a child: it inherits the raised limit) holds a
  // descriptor per worker; this process, two per simulated worker.
  // (With relays: a descriptor per relay; each relay, one per worker behind it.)
  const proto::DescriptorLimit limit = proto::RaiseDescriptorLimit();
  const int coordinator_room = proto::PeersWithin(limit.soft);
  if (o.workers > coordinator_room * std::max(1, o.relays)) {
    return Status::InvalidArgument(
        std::to_string(o.workers) +
        " simulated workers need as many descriptors in the "
        "coordinator, whose open-file limit " +
        proto::Describe(limit) + " holds " + std::to_string(coordinator_room) +
        " peers: lower --workers, or raise the hard limit (`ulimit -Hn` as root, LimitNOFILE)");
  }
  const int sims_per_process = o.sims_per_process > 0 ? o.sims_per_process : SimsWithin(limit.soft);
  std::vector<std::string> coordinator_args;
  if (o.coordinator_nice != 0) {
    // nice execs the coordinator: the same pid, whose memory is read.
    coordinator_args = {"/usr/bin/nice", "-n", std::to_string(o.coordinator_nice)};
  }
  coordinator_args.insert(
      coordinator_args.end(),
      {o.strider_binary, "coordinator", "--bind", "tcp://127.0.0.1:*", "--out", o.run_dir,
       "--config", toml, "--quiet", "--wait-workers", std::to_string(o.workers)});
  if (o.relays > 0) {
    coordinator_args.insert(coordinator_args.end(), {"--relay-bind", "tcp://127.0.0.1:*"});
  }
  const pid_t pid = Spawn(coordinator_args, o.run_dir + "/coordinator.log");
  if (pid <= 0) return Status::IoError("cannot start " + o.strider_binary);
  const int64_t deadline = NowMs() + 1000LL * o.timeout_seconds;
  const std::string endpoint = WaitForEndpoint(o.run_dir + "/endpoint", pid, deadline);
  if (endpoint.empty()) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return Status::NotFound("the coordinator wrote no endpoint or exited at start; see " +
                            o.run_dir + "/coordinator.log");
  }

  std::vector<pid_t> relays;
  std::vector<std::string> endpoints = {endpoint};
  if (o.relays > 0) {
    auto started = StartRelays(o, pid, deadline, &relays);
    if (!started.ok()) {
      for (pid_t p : relays) kill(p, SIGKILL), waitpid(p, nullptr, 0);
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      return started.status();
    }
    endpoints = *started;
    r.relays = o.relays;
  }

  std::atomic<bool> stop{false};
  SimCounts all;
  if (sims_per_process >= o.workers && o.relays == 0) {
    SimCounts counts;
    std::thread serve([&] {
      counts =
          ServeOnThreads(endpoint, 0, o.workers, o.threads, stop, [pid] { kill(pid, SIGKILL); });
    });
    // Waits for the coordinator with its resource usage (peak RSS).
    const ChildExit exit = WaitChild(pid, deadline);
    NoteExit(o, exit, &r);
    // Simulated workers leave on their BYE; give stragglers a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop.store(true);
    serve.join();
    all = counts;
  } else {
    auto sims = RunSimProcesses(o, endpoints, sims_per_process, pid, deadline, &r);
    r.relay_peak_rss_kb = StopRelays(relays);
    if (!sims.ok()) return sims.status();
    all = *sims;
  }
  if (!all.error.empty()) return Status::IoError(all.error);

  const uint64_t in = all.messages_in, out = all.messages_out;
  r.units_received = all.units, r.results_sent = all.results;
  r.refused_by_coordinator = all.refused;
  ReadMetrics(o.run_dir, o.workers, &r);
  const double g = std::max(1, r.generations_completed);
  r.messages_in_per_generation = static_cast<double>(out) / g;  // into the coordinator
  r.messages_out_per_generation = static_cast<double>(in) / g;
  FindProblems(o, &r);
  return r;
}

}  // namespace strider::bench

namespace strider::bench {

void SimCounts::Add(const SimCounts& o) {
  messages_in += o.messages_in, messages_out += o.messages_out;
  units += o.units, results += o.results, refused += o.refused;
  if (error.empty()) error = o.error;
}

std::string SimCountsJson(const SimCounts& c) {
  return nlohmann::json{
      {"messages_in", c.messages_in}, {"messages_out", c.messages_out}, {"units", c.units},
      {"results", c.results},         {"refused", c.refused},           {"error", c.error}}
      .dump();
}

bool ParseSimCounts(const std::string& text, SimCounts* c) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return false;
  try {
    c->messages_in = j.at("messages_in").get<uint64_t>();
    c->messages_out = j.at("messages_out").get<uint64_t>();
    c->units = j.at("units").get<uint64_t>();
    c->results = j.at("results").get<uint64_t>();
    c->refused = j.at("refused").get<uint64_t>();
    c->error = j.at("error").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return false;
  }
  return true;
}

int SimsWithin(uint64_t soft) {
  // Two descriptors a simulated worker; 256 kept for the threads' contexts
  // (an epoll and a mailbox each), the logs and stdio.
  const uint64_t n = soft > 258 ? (soft - 256) / 2 : 1;
  return static_cast<int>(std::min<uint64_t>(n, 1000000));
}

SimCounts RunLoadSims(const LoadSimOptions& o, const std::atomic<bool>& stop) {
  (void)proto::RaiseDescriptorLimit();
  std::atomic<bool> halt{false}, finished{false};
  const int64_t deadline = NowMs() + 1000LL * o.timeout_seconds;
  std::thread timer([&] {
    while (!finished.load()) {
      if (stop.load() || NowMs() > deadline) halt.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  SimCounts c = ServeOnThreads(o.endpoint, o.first, o.first + o.count, o.threads, halt, nullptr);
  finished.store(true);
  timer.join();
  return c;
}

}  // namespace strider::bench
