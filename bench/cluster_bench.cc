#include "bench/cluster_bench.h"

#include "bench/median.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "common/policy_network.h"
#include "common/policy_spec.h"
#include "coordinator/es_coordinator.h"
#include "coordinator/es_state.h"
#include "proto/codec.h"
#include "proto/transport.h"
#include "run/run_files.h"
#include "worker/unit_evaluator.h"

namespace strider::bench {
namespace {

// A worker that answers every unit at once with made-up outcomes.
void FakeWorker(const std::string& endpoint, int index, const std::atomic<bool>& stop) {
  zmq::context_t ctx(1);
  zmq::socket_t s(ctx, zmq::socket_type::dealer);
  proto::WireLimits limits;
  proto::ConfigureSocket(s, limits);
  s.connect(endpoint);
  std::string run_id;
  uint64_t seq = 0;
  auto send = [&](wire::Kind kind, const google::protobuf::MessageLite& body) {
    proto::Send(s, nullptr, proto::MakeHeader(kind, run_id, ++seq), body);
  };
  wire::Hello hello;
  hello.set_worker_name("fake-" + std::to_string(index));
  send(wire::HELLO, hello);
  uint64_t draw = static_cast<uint64_t>(index) * 7919;
  while (!stop.load()) {
    zmq::pollitem_t item{s.handle(), 0, ZMQ_POLLIN, 0};
    if (!proto::PollIn(item, 20)) continue;
    proto::RawMessage m;
    while (proto::Receive(s, false, &m, /*split_body=*/true) == proto::RecvStatus::kOk) {
      wire::Header h;
      if (!proto::DecodeHeader(m.header, limits, "", &h).ok()) continue;
      if (h.kind() == wire::WELCOME) {
        run_id = h.run_id();
        for (int k = 0; k < 2; ++k) send(wire::WORK_REQUEST, wire::WorkRequest{});
      } else if (h.kind() == wire::WORK_UNIT) {
        wire::WorkUnit u;
        if (!proto::DecodeBody(m.body, limits, &u).ok()) continue;
        wire::UnitResult r;
        r.set_generation(u.generation());
        r.set_unit_id(u.unit_id());
        const int per_item = u.kind() == wire::TRAIN ? 2 : 1;
        for (int k = 0; k < per_item * u.items_size(); ++k) {
          auto* o = r.add_outcomes();
          o->set_ret(static_cast<double>(++draw * 2654435761u % 1000) / 10.0);
          o->set_steps(100);
        }
        auto* st = r.mutable_obs_stats();
        for (int k = 0; k < common::kPolicyObsSize; ++k) {
          st->add_sum(0);
          st->add_sumsq(0);
        }
        st->set_count(0);
        send(wire::UNIT_RESULT, r);
        send(wire::WORK_REQUEST, wire::WorkRequest{});
      } else if (h.kind() == wire::BYE) {
        return;
      }
      m = proto::RawMessage{};
    }
  }
}

}  // namespace

std::vector<GenerationFigures> ReadGenerationFigures(const std::string& run_dir, int skip) {
  std::vector<GenerationFigures> rows;
  std::ifstream in(run_dir + "/metrics.jsonl");
  std::string line;
  int k = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || k++ < skip) continue;
    GenerationFigures f;
    f.steps_per_second = j.value("steps_per_second", 0.0);
    f.generation_seconds = j.value("generation_seconds", 0.0);
    f.coordinator_busy_seconds = j.value("coordinator_busy_seconds", 0.0);
    f.bytes_in = j.value("bytes_in", 0.0);
    f.bytes_out = j.value("bytes_out", 0.0);
    rows.push_back(f);
  }
  return rows;
}

GenerationFigures MedianFigures(const std::vector<GenerationFigures>& rows) {
  std::vector<double> a, b, c, d, e;
  for (const auto& r : rows) {
    a.push_back(r.steps_per_second);
    b.push_back(r.generation_seconds);
    c.push_back(r.coordinator_busy_seconds);
    d.push_back(r.bytes_in);
    e.push_back(r.bytes_out);
  }
  return GenerationFigures{Median(a), Median(b), Median(c), Median(d), Median(e)};
}

std::vector<GenerationFigures> RunLocalBaseline(const config::EsConfig& config,
                                                const std::string& init_from) {
  coordinator::EsState state(config);
  if (!init_from.empty()) {
    auto ckpt = run::LoadCheckpoint(init_from);
    if (!ckpt.ok() || !state.WarmStartFrom(*ckpt).ok()) return {};
  }
  worker::UnitEvaluator evaluator(config);
  std::vector<GenerationFigures> rows;
  while (!state.finished()) {
    const auto t0 = std::chrono::steady_clock::now();
    wire::GenerationData data;
    state.FillGenerationData(&data);
    const worker::PolicySnapshot snap = worker::SnapshotFromWire(data);
    for (const coordinator::UnitSpec& u : state.MakeUnits()) {
      wire::WorkUnit unit;
      unit.set_generation(state.generation());
      unit.set_unit_id(u.id);
      unit.set_kind(u.kind == coordinator::UnitKindTag::kTrain ? wire::TRAIN : wire::EVAL);
      unit.mutable_items()->Assign(u.items.begin(), u.items.end());
      const auto checked = state.CheckResult(u, evaluator.Evaluate(unit, snap));
      if (!checked.ok()) std::abort();  // the evaluator's own results always pass
      state.StoreResult(u, *checked);
    }
    const coordinator::GenerationStats st = state.Update();
    GenerationFigures f;
    f.generation_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    f.steps_per_second = static_cast<double>(st.train_steps + st.eval_steps) / f.generation_seconds;
    rows.push_back(f);
  }
  return rows;
}

std::vector<GenerationFigures> RunCoordinatorBench(const CoordinatorBenchOptions& o,
                                                   int* num_params) {
  std::filesystem::remove_all(o.run_dir);
  coordinator::CoordinatorOptions co;
  co.server.bind = "tcp://127.0.0.1:*";
  co.server.run_dir = o.run_dir;
  co.server.quiet = true;
  co.config.population = o.population;
  co.config.hidden = o.hidden;
  co.config.generations = o.generations;
  co.config.eval_every = 0;
  co.config.checkpoint_every = 1000000;
  co.server.metrics = o.metrics;
  *num_params = common::PolicyNumParams(co.config);
  std::atomic<bool> stop{false};
  std::vector<std::thread> fakes;
  co.server.on_listening = [&](const std::string& endpoint) {
    for (int k = 0; k < o.fake_workers; ++k) {
      fakes.emplace_back([endpoint, k, &stop] { FakeWorker(endpoint, k, stop); });
    }
  };
  const std::atomic<bool> never{false};  // the run ends with its generations
  coordinator::RunEsCoordinator(co, never);
  stop.store(true);
  for (auto& t : fakes) t.join();
  return ReadGenerationFigures(o.run_dir, 2);
}

}  // namespace strider::bench
