// Registered peers that misbehave against a real run, with rogue clients of
// the test's own beside real workers: a peer that forges results for units it
// was never given, and one that asks for every unit first and never answers.
// The run ends bit-identical to an undisturbed one, every forged result is
// counted, and the hoarder delays nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/es_params.h"
#include "tests/support/es_run.h"
#include "tests/support/process.h"
#include "tests/support/rogue_client.h"
#include "worker/unit_evaluator.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// A result for unit `id` (2 pairs) of `generation` that would win every rank:
// valid in every field, and false.
wire::UnitResult Forged(uint64_t generation, uint64_t id) {
  wire::UnitResult r;
  r.set_generation(generation);
  r.set_unit_id(id);
  for (int k = 0; k < 4; ++k) {
    auto* o = r.add_outcomes();
    o->set_ret(1000);
    o->set_steps(10);
  }
  auto* st = r.mutable_obs_stats();
  for (int k = 0; k < 24; ++k) st->add_sum(0), st->add_sumsq(0);
  st->set_count(0);
  return r;
}

TEST(EsRoguePeers, ResultsForUnitsNeverGivenToTheSenderAreRefusedAndCounted) {
  DisturbedRun run;
  ASSERT_NO_FATAL_FAILURE(StartDisturbedRun("forge", kShortRun, &run));

  // Registered, never asks for work: results for all 4 units of generation
  // 0, three times, before any worker is there to do them.
  Rogue rogue(run.endpoint);
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));
  constexpr int kRounds = 3, kUnits = 4;
  for (int round = 0; round < kRounds; ++round) {
    for (uint64_t id = 0; id < kUnits; ++id) rogue.Send(wire::UNIT_RESULT, Forged(0, id));
  }
  // The rogue's HELLO again is answered after its results were handled.
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));
  const auto worker = testing::StartWorker(run.dir, run.endpoint, "honest");
  ASSERT_EQ(run.coordinator->Wait(120s), 0) << testing::ReadFile(run.dir + "/coordinator.log");

  EXPECT_TRUE(testing::EsParams(run.dir) == testing::EsParams(run.clean))
      << "the final parameters differ";
  const auto rows = testing::Rows(run.dir);
  const auto clean_rows = testing::Rows(run.clean);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["max_return"], clean_rows[0]["max_return"]);  // not 1000
  EXPECT_EQ(rows.back()["rejected"]["not_leased"].get<int>(), kRounds * kUnits)
      << rows.back()["rejected"].dump();
  EXPECT_NE(testing::ReadFile(run.dir + "/coordinator.log").find("which was not given it"),
            std::string::npos);
}

// A rogue that registers, asks for 1024 units and never answers, but keeps
// its connection alive with heartbeats; it counts the units it gets.
class Hoarder {
 public:
  explicit Hoarder(const std::string& endpoint) : rogue_(endpoint) {
    wire::Welcome welcome;
    Register(rogue_, &welcome);
    for (int k = 0; k < 1024; ++k) rogue_.Send(wire::WORK_REQUEST, wire::WorkRequest{});
    thread_ = std::thread([this] {
      std::string body;
      while (!stop_.load()) {
        rogue_.Expect(wire::BYE, &body, 300ms, wire::WORK_UNIT, &units_);
        rogue_.Send(wire::HEARTBEAT, wire::Heartbeat{});
      }
    });
  }
  ~Hoarder() { Stop(); }
  // Stops it; the units it was given.
  int units() {
    Stop();
    return units_;
  }

 private:
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  Rogue rogue_;
  std::atomic<bool> stop_{false};
  int units_ = 0;
  std::thread thread_;
};

const std::vector<std::string> kHoardRun =
    EsFlags({.seed = 5, .generations = 6, .population = 32, .quiet = true});

TEST(EsRoguePeers, AHoarderThatAsksForEverythingFirstIsGivenOneUnitAndDelaysNothing) {
  const std::string clean = FreshDir("hoard-clean");
  std::string endpoint;
  const auto t0 = std::chrono::steady_clock::now();
  {
    const auto coordinator = testing::StartCoordinator(clean, kHoardRun, &endpoint);
    ASSERT_FALSE(endpoint.empty());
    const auto w1 = testing::StartWorker(clean, endpoint, "honest-1");
    const auto w2 = testing::StartWorker(clean, endpoint, "honest-2");
    ASSERT_EQ(coordinator->Wait(120s), 0);
  }
  const double clean_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string dir = FreshDir("hoard");
  const auto coordinator = testing::StartCoordinator(dir, kHoardRun, &endpoint);
  ASSERT_FALSE(endpoint.empty());
  Hoarder hoarder(endpoint);  // registered and asking before the honest workers exist
  const auto t1 = std::chrono::steady_clock::now();
  const auto w1 = testing::StartWorker(dir, endpoint, "honest-1");
  const auto w2 = testing::StartWorker(dir, endpoint, "honest-2");
  ASSERT_EQ(coordinator->Wait(120s), 0) << testing::ReadFile(dir + "/coordinator.log");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  EXPECT_TRUE(testing::EsParams(dir) == testing::EsParams(clean)) << "the final parameters differ";
  // On probation it had room for one unit; holding it through generation 0
  // left it none. No lease had to run out (15 s each, before).
  EXPECT_EQ(hoarder.units(), 1);
  const auto rows = testing::Rows(dir);
  ASSERT_EQ(rows.size(), 6u);
  int reassigned = 0;
  for (const auto& row : rows) reassigned += row["units_reassigned"].get<int>();
  EXPECT_EQ(reassigned, 0);
  EXPECT_EQ(rows.back()["peers"]["no_room"].get<int>(), 1) << rows.back()["peers"].dump();
  EXPECT_GE(rows.back()["peers"]["misses"].get<int>(), 1);
  // Same work as the clean run: well under one lease of delay, on a loaded machine.
  EXPECT_LT(seconds, clean_seconds + 10) << "clean " << clean_seconds << " s";
}

// A hoarder cut off gets nothing back by going silent until it is presumed
// dead and saying HELLO again on the same connection: its standing is kept.
TEST(EsRoguePeers, AHoarderPresumedDeadThatRegistersAgainStillGetsNothing) {
  const std::string dir = FreshDir("hoard-again");
  std::ofstream(dir + "/fast.toml") << "heartbeat_ms = 100\n";
  std::string endpoint;
  const auto coordinator = testing::StartCoordinator(
      dir, testing::With(kHoardRun, {"--config", dir + "/fast.toml"}), &endpoint);
  ASSERT_FALSE(endpoint.empty());
  Rogue rogue(endpoint);
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));
  for (int k = 0; k < 1024; ++k) rogue.Send(wire::WORK_REQUEST, wire::WorkRequest{});
  const auto w1 = testing::StartWorker(dir, endpoint, "honest-1");
  const auto w2 = testing::StartWorker(dir, endpoint, "honest-2");
  testing::AwaitFirstRow(dir, 5ms);  // generation 0 done: the hoarder slacked through it
  ASSERT_GE(testing::WaitFor(dir + "/coordinator.log", "worker rogue is silent", 1, 30s), 0);
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));  // the same connection
  for (int k = 0; k < 1024; ++k) rogue.Send(wire::WORK_REQUEST, wire::WorkRequest{});
  int units = 0;
  std::string body;
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < end) {
    rogue.Expect(wire::BYE, &body, 50ms, wire::WORK_UNIT, &units);
    rogue.Send(wire::HEARTBEAT, wire::Heartbeat{});
  }
  EXPECT_EQ(units, 0);
  ASSERT_EQ(coordinator->Wait(120s), 0) << testing::ReadFile(dir + "/coordinator.log");
}

// A rogue worker that lies: it registers, asks for units, computes each one
// truly and sends it back changed (its first return + 1000), and keeps its
// connection alive; it counts the units it was given.
class Liar {
 public:
  explicit Liar(const std::string& endpoint) : rogue_(endpoint) {
    wire::Welcome welcome;
    Register(rogue_, &welcome);
    auto config = proto::FromWire(welcome.config());
    if (!config.ok()) return;
    evaluator_ = std::make_unique<worker::UnitEvaluator>(*config);
    for (int k = 0; k < 2; ++k) rogue_.Send(wire::WORK_REQUEST, wire::WorkRequest{});
    thread_ = std::thread([this] { Loop(); });
  }
  ~Liar() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  int units() const { return units_.load(); }

 private:
  void Loop() {
    std::string body;
    std::optional<worker::PolicySnapshot> snapshot;
    while (!stop_.load()) {
      if (!rogue_.Expect(wire::WORK_UNIT, &body, 300ms)) {
        rogue_.Send(wire::HEARTBEAT, wire::Heartbeat{});
        continue;
      }
      wire::WorkUnit unit;
      if (!unit.ParseFromString(body)) continue;
      ++units_;
      if (unit.has_data()) snapshot = worker::SnapshotFromWire(unit.data());
      if (!snapshot || snapshot->generation != unit.generation()) continue;
      wire::UnitResult r = evaluator_->Evaluate(unit, *snapshot);
      r.mutable_outcomes(0)->set_ret(r.outcomes(0).ret() + 1000);
      rogue_.Send(wire::UNIT_RESULT, r);
      rogue_.Send(wire::WORK_REQUEST, wire::WorkRequest{});
    }
  }
  Rogue rogue_;
  std::unique_ptr<worker::UnitEvaluator> evaluator_;
  std::atomic<bool> stop_{false};
  std::atomic<int> units_{0};
  std::thread thread_;
};

const std::vector<std::string> kVerifyRun =
    EsFlags({.seed = 7, .generations = 4, .population = 24, .quiet = true});

// A run of kVerifyRun with verify = 1 and a liar registered first: its
// folder, how many units the liar was given, the coordinator's last metrics row.
struct LiarRun {
  std::string dir;
  int liar_units = 0;
  nlohmann::json row;
};

// The run of kVerifyRun with verify = 1 and a liar registered first, beside
// `honest` real workers, in FreshDir(name), which must end with the
// parameters of the undisturbed run (FreshDir(name + "-clean")), trained first.
void RunWithALiar(const std::string& name, int honest, LiarRun* liar_run) {
  DisturbedRun run;
  ASSERT_NO_FATAL_FAILURE(StartDisturbedRun(name, kVerifyRun, &run, "verify = 1\n"));
  Liar liar(run.endpoint);
  std::vector<std::unique_ptr<Process>> workers;
  for (int k = 0; k < honest; ++k) {
    workers.push_back(testing::StartWorker(run.dir, run.endpoint, "honest-" + std::to_string(k)));
  }
  EXPECT_EQ(run.coordinator->Wait(180s), 0) << testing::ReadFile(run.dir + "/coordinator.log");
  liar_run->dir = run.dir;
  liar_run->liar_units = liar.units();
  liar_run->row = testing::LastRow(run.dir);
  EXPECT_TRUE(testing::EsParams(run.dir) == testing::EsParams(run.clean))
      << "the final parameters differ";
}

TEST(EsRoguePeers, WithVerifyOneALyingWorkerIsCaughtAndChangesNothing) {
  LiarRun run;
  ASSERT_NO_FATAL_FAILURE(RunWithALiar("liar", 2, &run));
  ASSERT_TRUE(run.row.contains("verify")) << run.row.dump();
  EXPECT_EQ(run.row["verify"]["liars"].get<int>(), 1) << run.row["verify"].dump();
  // Caught by an honest worker's copy, or, if it was alone for a heartbeat,
  // by the coordinator's.
  EXPECT_GE(
      run.row["verify"]["mismatches"].get<int>() + run.row["verify"]["computed_here"].get<int>(), 1)
      << run.row["verify"].dump();
  EXPECT_EQ(run.row["peers"]["banned"].get<int>(), 1) << run.row["peers"].dump();
  const std::string log = testing::ReadFile(run.dir + "/coordinator.log");
  EXPECT_NE(log.find("worker rogue returned a false result"), std::string::npos) << log;
  // On probation it held one unit at a time, and got nothing after its lie
  // was found: far fewer than the run's 24 units.
  EXPECT_LT(run.liar_units, 8);
}

// With one honest worker beside the liar, no second worker is left to verify
// once the liar is caught: the coordinator computes every unit's second result.
TEST(EsRoguePeers, WithVerifyOneAndASingleHonestWorkerTheCoordinatorVerifiesEachUnit) {
  LiarRun run;
  ASSERT_NO_FATAL_FAILURE(RunWithALiar("liar-alone", 1, &run));
  EXPECT_EQ(run.row["verify"]["liars"].get<int>(), 1) << run.row["verify"].dump();
  EXPECT_GE(run.row["verify"]["computed_here"].get<int>(), 12) << run.row["verify"].dump();
}

}  // namespace
}  // namespace strider
