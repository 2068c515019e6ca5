#include "bench/a3c_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "bench/local_a3c.h"
#include "bench/median.h"
#include "common/normalizer.h"
#include "config/a3c_shape.h"
#include "coordinator/a3c_server.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/transport.h"

namespace strider::bench {
namespace {

using Clock = std::chrono::steady_clock;

// A pusher: registers, pulls, then pushes the same small gradient and waits
// for each answer, recording the round trip's latency once `measuring`.
class Pusher {
 public:
  Pusher(zmq::context_t& ctx, const std::string& endpoint, int index, int num_params,
         uint32_t steps)
      : socket_(ctx, zmq::socket_type::dealer), steps_(steps) {
    proto::ConfigureSocket(socket_, limits_);
    socket_.connect(endpoint);
    gradient_.assign(static_cast<size_t>(num_params), 0.0f);
    for (size_t k = 0; k < gradient_.size(); ++k)
      gradient_[k] = 1e-6f * (static_cast<float>(k % 7) - 3.0f);
    name_ = "pusher-" + std::to_string(index);
  }

  void Run(const std::atomic<bool>& measuring, const std::atomic<bool>& stop,
           std::vector<double>* latencies_ms) {
    wire::Hello hello;
    hello.set_worker_name(name_);
    hello.set_algorithm(wire::ALGO_A3C);
    Send(wire::HELLO, hello);
    if (!Await(wire::WELCOME, stop)) return;
    Send(wire::A3C_PULL, wire::A3cPull{});
    if (!Await(wire::A3C_PARAMS, stop)) return;
    wire::A3cPush push;
    push.mutable_gradient()->Assign(gradient_.begin(), gradient_.end());
    push.set_steps(steps_);
    common::ObsStats stats(common::kPolicyObsSize);
    stats.count = steps_;
    proto::ToWire(stats, push.mutable_obs_stats());
    while (!stop.load()) {
      push.set_push_seq(++push_seq_);
      push.set_version(version_);
      const auto t0 = Clock::now();
      Send(wire::A3C_PUSH, push);
      if (!Await(wire::A3C_PARAMS, stop)) return;
      if (measuring.load()) {
        latencies_ms->push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
    }
  }

 private:
  template <typename M>
  void Send(wire::Kind kind, const M& body) {
    proto::Send(socket_, nullptr, proto::MakeHeader(kind, run_id_, ++seq_), body);
  }
  // Waits for a message of `kind` (skipping heartbeats); false on stop.
  bool Await(wire::Kind kind, const std::atomic<bool>& stop) {
    while (!stop.load()) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      if (!proto::PollIn(item, 50)) continue;
      proto::RawMessage m;
      if (proto::Receive(socket_, false, &m) != proto::RecvStatus::kOk) continue;
      wire::Header h;
      if (!proto::DecodeHeader(m.header, limits_, "", &h).ok()) continue;
      if (h.kind() != kind) continue;
      if (kind == wire::WELCOME) {
        wire::Welcome w;
        if (!proto::DecodeBody(m.body, limits_, &w).ok()) continue;
        run_id_ = w.run_id();
      } else if (kind == wire::A3C_PARAMS) {
        wire::A3cParams p;
        if (!proto::DecodeBody(m.body, limits_, &p).ok()) continue;
        version_ = p.version();
      }
      return true;
    }
    return false;
  }

  zmq::socket_t socket_;
  proto::WireLimits limits_;
  std::vector<float> gradient_;
  std::string name_, run_id_;
  uint32_t steps_;
  uint64_t seq_ = 0, push_seq_ = 0, version_ = 0;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

std::vector<nlohmann::json> ProgressRows(const std::string& run_dir) {
  std::ifstream in(run_dir + "/metrics.jsonl");
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("row", "") == "progress") rows.push_back(std::move(j));
  }
  return rows;
}

}  // namespace

A3cServerBenchReport RunA3cServerBench(const A3cServerBenchOptions& o) {
  coordinator::A3cServerOptions so;
  so.server.bind = "tcp://127.0.0.1:*";
  so.server.run_dir = o.run_dir;
  so.server.quiet = true;
  so.config.hidden = o.hidden;
  so.config.total_steps = 100'000'000'000ull;  // stopped by the benchmark
  so.config.eval_every_steps = 0;
  so.config.checkpoint_every_s = 1000000;
  so.config.max_staleness = 1000;  // every push applied: the full update cost
  std::mutex mu;
  std::condition_variable cv;
  std::string endpoint;
  so.server.on_listening = [&](const std::string& ep) {
    {
      std::lock_guard<std::mutex> l(mu);
      endpoint = ep;
    }
    cv.notify_all();
    if (o.on_listening) o.on_listening(ep);
  };
  std::atomic<bool> server_stop{false};
  std::thread server([&] { coordinator::RunA3cServer(so, server_stop); });
  {
    std::unique_lock<std::mutex> l(mu);
    cv.wait(l, [&] { return !endpoint.empty(); });
  }
  A3cServerBenchReport r;
  r.num_params = common::ActorCritic(config::A3cShape(so.config)).num_params();
  const uint32_t steps = static_cast<uint32_t>(so.config.envs_per_learner * so.config.n_steps);
  zmq::context_t ctx(1);
  std::atomic<bool> measuring{false}, stop{false};
  std::vector<std::vector<double>> lat(static_cast<size_t>(o.pushers));
  std::vector<std::thread> threads;
  for (int k = 0; k < o.pushers; ++k) {
    threads.emplace_back([&, k] {
      Pusher p(ctx, endpoint, k, r.num_params, steps);
      p.Run(measuring, stop, &lat[static_cast<size_t>(k)]);
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  measuring.store(true);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  measuring.store(false);
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  stop.store(true);
  for (auto& t : threads) t.join();
  server_stop.store(true);
  server.join();
  std::vector<double> all;
  for (const auto& v : lat) all.insert(all.end(), v.begin(), v.end());
  r.round_trips = all.size();
  r.round_trips_per_second = static_cast<double>(all.size()) / secs;
  r.p50_ms = Percentile(all, 0.5);
  r.p99_ms = Percentile(all, 0.99);
  r.max_ms = all.empty() ? 0 : *std::max_element(all.begin(), all.end());
  std::vector<double> pps;
  for (const auto& j : ProgressRows(o.run_dir)) pps.push_back(j.value("pushes_per_second", 0.0));
  r.server_pushes_per_second = Median(pps);
  return r;
}

double A3cLocalBaselineStepsPerSecond(const config::A3cConfig& config, uint64_t steps) {
  LocalA3c local(config);
  uint64_t done = 0;
  const auto t0 = Clock::now();
  while (done < steps) done += static_cast<uint64_t>(local.Step().rollout.steps);
  return static_cast<double>(done) / std::chrono::duration<double>(Clock::now() - t0).count();
}

double A3cRunStepsPerSecond(const std::string& run_dir) {
  const auto rows = ProgressRows(run_dir);
  if (rows.empty()) return 0;
  if (rows.size() == 1) {
    const double secs = rows[0].value("elapsed_seconds", 0.0);
    return secs > 0 ? rows[0].value("env_steps_total", 0.0) / secs : 0;
  }
  const auto& a = rows.front();
  const auto& b = rows.back();
  const double steps = b.value("env_steps_total", 0.0) - a.value("env_steps_total", 0.0);
  const double secs = b.value("elapsed_seconds", 0.0) - a.value("elapsed_seconds", 0.0);
  return secs > 0 ? steps / secs : 0;
}

}  // namespace strider::bench
