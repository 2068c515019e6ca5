// Hostile input against a real run: a rogue client on a real socket sends
// garbage, truncated, oversized, wrong-version, wrong-run, unregistered,
// NaN-carrying, duplicate and stale messages while real workers train. The
// run's parameters stay bit-identical to an undisturbed run, and every kind
// of rejection is counted in the metrics.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/transport.h"
#include "tests/support/es_params.h"
#include "tests/support/es_run.h"
#include "tests/support/process.h"
#include "tests/support/rogue_client.h"
#include "worker/unit_evaluator.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

TEST(EsHostile, RogueClientChangesNothingAndEveryRejectionIsCounted) {
  DisturbedRun run;
  ASSERT_NO_FATAL_FAILURE(StartDisturbedRun("hostile", kShortRun, &run));

  Rogue rogue(run.endpoint);
  wire::Header h;
  h.set_protocol_version(proto::kProtocolVersion);
  h.set_kind(wire::WORK_REQUEST);
  rogue.Raw({"\xff\xfe garbage", "x"});                     // garbage
  rogue.Raw({h.SerializeAsString()});                       // truncated
  rogue.Raw({std::string(4096, '\x08'), ""});               // oversized header
  rogue.Send(wire::WORK_REQUEST, wire::WorkRequest{}, 99);  // wrong version
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));
  const std::string other_run = "not-this-run";
  rogue.Send(wire::WORK_REQUEST, wire::WorkRequest{}, proto::kProtocolVersion,
             &other_run);        // wrong run
  Rogue stranger(run.endpoint);  // knows the run id, never registered
  stranger.Send(wire::WORK_REQUEST, wire::WorkRequest{}, proto::kProtocolVersion,
                &rogue.run_id());  // unexpected

  wire::UnitResult truth;
  ASSERT_NO_FATAL_FAILURE(TakeUnitAndComputeTruth(rogue, welcome, &truth));

  wire::UnitResult poisoned = truth;  // NaN return: invalid
  poisoned.mutable_outcomes(0)->set_ret(std::nan(""));
  rogue.Send(wire::UNIT_RESULT, poisoned);
  rogue.Send(wire::UNIT_RESULT, truth);  // accepted: it is the true result
  rogue.Send(wire::UNIT_RESULT, truth);  // duplicate

  // Real workers do the rest; replay the old result once the run moved on.
  auto worker = std::make_unique<Process>(
      std::vector<std::string>{"worker", "--connect", run.endpoint, "--name", "honest"},
      run.dir + "/worker.log");
  AwaitFirstRow(run.dir, 10ms);
  rogue.Send(wire::UNIT_RESULT, truth);  // stale
  ASSERT_EQ(run.coordinator->Wait(120s), 0) << testing::ReadFile(run.dir + "/coordinator.log");

  EXPECT_EQ(testing::EsParams(run.dir), testing::EsParams(run.clean));
  const auto j = LastRow(run.dir);
  const auto& rejected = j["rejected"];
  for (const char* kind : {"garbage", "truncated", "oversized", "wrong_version", "wrong_run",
                           "unexpected", "invalid", "duplicate", "stale"}) {
    EXPECT_GE(rejected[kind].get<int>(), 1) << kind << " in " << rejected.dump();
  }
}

// What a flood sent, by the kind of rejection each message must get.
struct FloodCounts {
  int garbage = 0, truncated = 0, oversized = 0, wrong_version = 0, wrong_run = 0, unexpected = 0;
  int results = 0;  // NaN-carrying and replayed results: invalid, stale, duplicate or late
};

// One burst of `rounds` rounds of every kind of bad message from a registered
// rogue and a new, unregistered stranger; `truth` is a true result to replay.
// Ends with a HELLO from each: its WELCOME proves that the coordinator has
// handled the whole burst (it handles one connection's messages in order).
void Flood(Rogue& rogue, const std::string& endpoint, const wire::UnitResult& truth, int rounds,
           FloodCounts* n) {
  // The rogue registers again first: on a loaded machine a generation can
  // outlast three heartbeats, and a rogue silent that long is presumed dead,
  // which would make every message of the burst "unexpected".
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome, 20s)) << "the run ended before the flood";
  Rogue stranger(endpoint);
  const std::string bad_varint(11, '\xff');  // parses as no message at all
  const wire::Header h = proto::MakeHeader(wire::UNIT_RESULT, rogue.run_id(), 0);
  wire::Header unknown = h;
  unknown.set_kind(static_cast<wire::Kind>(99));
  wire::UnitResult poisoned = truth;
  poisoned.mutable_outcomes(0)->set_ret(std::nan(""));
  wire::UnitResult infinite = truth;
  infinite.mutable_obs_stats()->set_sum(3, INFINITY);
  const std::string other_run = "not-this-run";
  for (int r = 0; r < rounds; ++r) {
    rogue.Raw({bad_varint, "x"});                                       // garbage header
    rogue.Raw({unknown.SerializeAsString(), ""});                       // garbage: unknown kind
    rogue.Raw({h.SerializeAsString(), bad_varint});                     // garbage body
    rogue.Raw({h.SerializeAsString()});                                 // truncated: 1 frame
    rogue.Raw({h.SerializeAsString(), truth.SerializeAsString(), ""});  // truncated: 3 frames
    rogue.Raw({std::string(4096, '\x08'), truth.SerializeAsString()});  // oversized header
    rogue.Send(wire::UNIT_RESULT, truth, 7);                            // wrong version
    rogue.Send(wire::UNIT_RESULT, truth, proto::kProtocolVersion, &other_run);  // wrong run
    rogue.Send(wire::WORK_UNIT, wire::WorkUnit{});                              // unexpected kind
    stranger.Send(wire::UNIT_RESULT, truth, proto::kProtocolVersion,
                  &rogue.run_id());           // unexpected: unregistered
    rogue.Send(wire::UNIT_RESULT, poisoned);  // NaN return
    rogue.Send(wire::UNIT_RESULT, infinite);  // infinite statistics
    rogue.Send(wire::UNIT_RESULT, truth);     // replayed
    n->garbage += 3, n->truncated += 2, n->oversized += 1, n->wrong_version += 1;
    n->wrong_run += 1, n->unexpected += 2, n->results += 3;
  }
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome, 20s)) << "the run ended before the flood";
  ASSERT_NO_FATAL_FAILURE(Register(stranger, &welcome, 20s)) << "the run ended before the flood";
}

const std::vector<std::string> kFloodRun =
    EsFlags({.seed = 5, .generations = 10, .population = 48, .quiet = true});

TEST(EsHostile, FloodDuringTrainingChangesNothingAndEveryMessageIsCountedByKind) {
  DisturbedRun run;
  ASSERT_NO_FATAL_FAILURE(StartDisturbedRun("flood", kFloodRun, &run));

  // Register, take a real unit and compute its true result, to replay it.
  Rogue rogue(run.endpoint);
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(Register(rogue, &welcome));
  wire::UnitResult truth;
  ASSERT_NO_FATAL_FAILURE(TakeUnitAndComputeTruth(rogue, welcome, &truth));

  // A first burst while generation 0 waits for its workers, a second while
  // two real workers train.
  FloodCounts sent;
  ASSERT_NO_FATAL_FAILURE(Flood(rogue, run.endpoint, truth, 200, &sent));
  std::vector<std::unique_ptr<Process>> workers;
  for (const char* name : {"honest-1", "honest-2"}) {
    workers.push_back(std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", run.endpoint, "--name", name},
        run.dir + "/" + name + ".log"));
  }
  AwaitFirstRow(run.dir, 5ms);
  ASSERT_NO_FATAL_FAILURE(Flood(rogue, run.endpoint, truth, 200, &sent));
  ASSERT_EQ(run.coordinator->Wait(120s), 0) << testing::ReadFile(run.dir + "/coordinator.log");

  EXPECT_EQ(testing::EsParams(run.dir), testing::EsParams(run.clean));
  int rows = 0;
  const auto j = LastRow(run.dir, &rows);
  ASSERT_EQ(rows, 10);
  const auto& rej = j["rejected"];
  // Kinds that only the rogues send: exactly what was sent.
  EXPECT_EQ(rej["garbage"].get<int>(), sent.garbage) << rej.dump();
  EXPECT_EQ(rej["truncated"].get<int>(), sent.truncated) << rej.dump();
  EXPECT_EQ(rej["oversized"].get<int>(), sent.oversized) << rej.dump();
  EXPECT_EQ(rej["wrong_version"].get<int>(), sent.wrong_version) << rej.dump();
  EXPECT_EQ(rej["wrong_run"].get<int>(), sent.wrong_run) << rej.dump();
  EXPECT_EQ(rej["unexpected"].get<int>(), sent.unexpected) << rej.dump();
  // Results: each rogue result is refused (invalid while its generation runs,
  // stale after, duplicate once its unit is in) or counted as the late copy
  // of a backed-up unit, but for the one replay that may be the first
  // result of its unit. Honest workers may add duplicates and late copies.
  const int refused = rej["invalid"].get<int>() + rej["stale"].get<int>() +
                      rej["duplicate"].get<int>() + j["late_backup_results"].get<int>();
  EXPECT_GE(refused, sent.results - 1) << j.dump();
  EXPECT_GE(rej["invalid"].get<int>(), 2 * 200) << "the first burst's NaN and infinite results";
}

}  // namespace
}  // namespace strider
