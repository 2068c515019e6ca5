// Relays (`strider relay`, relay/relay.h) with real processes over real
// sockets: workers behind a relay and a worker connected directly train the
// same bits as `strider train`; a SIGKILLed relay restarted on its endpoint
// gets its workers back and the run still ends bit-identical; CURVE holds on
// both of a relay's sides (a worker whose key the relay does not allow gets
// nothing); a direct peer that names itself as a worker behind a relay is
// refused, unanswered; a relay without its coordinator queues nothing; and
// A3C learners go through a relay as ES workers do.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <regex>
#include <sstream>

#include <zmq.hpp>

#include "proto/codec.h"
#include "proto/transport.h"
#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/es_run.h"
#include "tests/support/process.h"
#include "tests/support/reference_run.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// From the committed walking policy, so that a relay killed after the second
// generation dies mid-run.
const std::vector<std::string> kRun =
    EsFlags({.seed = 7, .generations = 10, .init_from = kCommittedWalker, .population = 16});

// The times (ms since the epoch, UTC) of the log lines that contain `needle`,
// from their spdlog stamps "[YYYY-mm-dd HH:MM:SS.mmm]".
std::vector<int64_t> LogTimesMs(const std::string& text, const std::string& needle) {
  std::vector<int64_t> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(needle) == std::string::npos || line.size() < 25 || line[0] != '[') continue;
    std::tm tm{};
    std::istringstream stamp(line.substr(1, 19));
    stamp >> std::get_time(&tm, "%Y-%m-%d %H:%M:%S");
    if (stamp.fail()) continue;
    out.push_back(static_cast<int64_t>(timegm(&tm)) * 1000 + std::stoi(line.substr(21, 3)));
  }
  return out;
}

// The parameters of the undisturbed run.
std::string TrainRelayReference() {
  const std::string dir = FreshDir("relay-reference");
  TrainClean(dir, With({"--quiet"}, kRun));
  return EsParams(dir);
}

class Relay : public ReferenceRunTest<TrainRelayReference> {
 protected:
  void SetUp() override {
    dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // A coordinator with a relay endpoint; sets endpoint_ and relay_endpoint_.
  std::unique_ptr<Process> Coordinator(const std::vector<std::string>& extra = {}) {
    auto p = std::make_unique<Process>(
        With(With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--relay-bind",
                   "tcp://127.0.0.1:*", "--quiet", "--out", run()},
                  kRun),
             extra),
        dir_ + "/coordinator.log");
    endpoint_ = WaitForFile(run() + "/endpoint", 10s);
    relay_endpoint_ = WaitForFile(run() + "/relay-endpoint", 10s);
    return p;
  }
  // A relay bound to `bind`; returns it and sets *endpoint to its endpoint.
  std::unique_ptr<Process> StartRelay(const std::string& bind, std::string* endpoint,
                                      const std::vector<std::string>& extra = {}) {
    const std::string file = dir_ + "/relay-" + std::to_string(++relays_) + ".endpoint";
    auto p = std::make_unique<Process>(
        With({"relay", "--connect", relay_endpoint_, "--bind", bind, "--endpoint-file", file},
             extra),
        dir_ + "/relay.log");
    *endpoint = WaitForFile(file, 10s);
    return p;
  }
  std::unique_ptr<Process> Worker(const std::string& endpoint, const std::string& name,
                                  const std::vector<std::string>& extra = {}) {
    return std::make_unique<Process>(With({"worker", "--connect", endpoint, "--name", name}, extra),
                                     dir_ + "/" + name + ".log");
  }
  std::string run() const { return dir_ + "/run"; }
  std::string log() const { return ReadFile(dir_ + "/coordinator.log"); }
  // Every process's log, for a failure's message: what each saw and when.
  std::string Logs() const {
    std::string all;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      if (e.path().extension() != ".log") continue;
      all += "\n===== " + e.path().filename().string() + "\n" + ReadFile(e.path().string());
    }
    return all;
  }

  std::string dir_, endpoint_, relay_endpoint_;
  int relays_ = 0;
};

TEST_F(Relay, WorkersBehindARelayAndOneDirectTrainTheSameBits) {
  auto c = Coordinator();
  ASSERT_FALSE(relay_endpoint_.empty()) << log();
  std::string relayed;
  auto relay = StartRelay("tcp://127.0.0.1:*", &relayed);
  ASSERT_FALSE(relayed.empty()) << ReadFile(dir_ + "/relay.log");
  auto a = Worker(relayed, "behind-1");
  auto b = Worker(relayed, "behind-2");
  auto d = Worker(endpoint_, "direct");
  ASSERT_EQ(c->Wait(120s), 0) << log();
  EXPECT_EQ(EsParams(run()), Reference());
  for (const char* name : {"behind-1", "behind-2", "direct"}) {
    EXPECT_NE(log().find(std::string("worker ") + name + " joined"), std::string::npos) << name;
  }
  // Each worker took part: the rows saw all three.
  int most = 0;
  for (const auto& row : Rows(run())) most = std::max(most, row["workers"].get<int>());
  EXPECT_EQ(most, 3);
  // The workers behind the relay leave on the coordinator's BYE, as direct ones do.
  EXPECT_EQ(a->Wait(20s), 0);
  EXPECT_EQ(b->Wait(20s), 0);
  EXPECT_EQ(d->Wait(20s), 0);
}

// The bound docs/cluster.md states: a worker behind a relay that died and
// listens again is registered again within 2 heartbeats of the relay
// listening (its socket reconnects every 100 ms; its next heartbeat is refused
// as an unknown peer's, and it says HELLO). Measured between the processes'
// own log timestamps (tens of ms here, loaded or not). And when the run is
// over, every worker leaves on the coordinator's BYE, which the coordinator
// delivers before its sockets close (proto::kByeLingerMs): under load a BYE
// still queued at exit was dropped, and its workers waited for a coordinator
// that was gone (issue 29).
TEST_F(Relay, AKilledRelayRestartedOnItsEndpointGetsItsWorkersBackAndTheBitsHold) {
  auto c = Coordinator();
  ASSERT_FALSE(relay_endpoint_.empty()) << log();
  std::string relayed;
  auto relay = StartRelay("tcp://127.0.0.1:*", &relayed);
  ASSERT_FALSE(relayed.empty());
  auto a = Worker(relayed, "behind-1");
  auto b = Worker(relayed, "behind-2");
  auto d = Worker(endpoint_, "direct");
  ASSERT_GE(WaitFor(run() + "/metrics.jsonl", "\n", 2, 60s), 0) << log();
  relay->Signal(SIGKILL);
  EXPECT_EQ(relay->Wait(5s), -1);
  std::this_thread::sleep_for(1s);
  std::string again;
  auto restarted = StartRelay(relayed, &again);  // the same endpoint
  ASSERT_EQ(again, relayed) << ReadFile(dir_ + "/relay.log");
  ASSERT_EQ(c->Wait(120s), 0) << Logs();
  EXPECT_EQ(EsParams(run()), Reference());
  // Every worker leaves on the coordinator's BYE.
  EXPECT_EQ(a->Wait(20s), 0) << Logs();
  EXPECT_EQ(b->Wait(20s), 0) << Logs();
  EXPECT_EQ(d->Wait(20s), 0) << Logs();

  // When the new relay listened: its "workers connect to" line, the second in the log.
  const std::vector<int64_t> listening =
      LogTimesMs(ReadFile(dir_ + "/relay.log"), "relay: workers connect to");
  ASSERT_EQ(listening.size(), 2u) << Logs();
  constexpr int64_t kHeartbeatMs = 1000;  // the run's (the default)
  for (const char* name : {"behind-1", "behind-2"}) {
    int64_t back_ms = -1;
    for (int64_t t : LogTimesMs(log(), std::string("worker ") + name + " joined")) {
      if (t >= listening[1]) {
        back_ms = t - listening[1];
        break;
      }
    }
    ASSERT_GE(back_ms, 0) << name << " never registered again through the new relay\n" << Logs();
    EXPECT_LE(back_ms, 2 * kHeartbeatMs) << name << Logs();
    std::printf("%s registered again %lld ms after the relay listened again\n", name,
                static_cast<long long>(back_ms));
  }
}

TEST_F(Relay, CurveOnBothSidesAndAWorkerTheRelayDoesNotAllowGetsNothing) {
  const std::string keys = dir_ + "/keys";
  for (const char* who : {"coordinator", "relay", "worker", "stranger"}) {
    Process k({"keygen", "--out", keys + "/" + who}, dir_ + "/keygen.log");
    ASSERT_EQ(k.Wait(10s), 0) << ReadFile(dir_ + "/keygen.log");
  }
  // The coordinator lets the relay in; the relay lets the worker in.
  std::filesystem::create_directories(dir_ + "/coordinator-allows");
  std::filesystem::copy_file(keys + "/relay.pub", dir_ + "/coordinator-allows/relay.pub");
  std::filesystem::create_directories(dir_ + "/relay-allows");
  std::filesystem::copy_file(keys + "/worker.pub", dir_ + "/relay-allows/worker.pub");
  auto c = Coordinator(
      {"--curve-secret", keys + "/coordinator.key", "--curve-allow", dir_ + "/coordinator-allows"});
  ASSERT_FALSE(relay_endpoint_.empty()) << log();
  std::string relayed;
  auto relay =
      StartRelay("tcp://127.0.0.1:*", &relayed,
                 {"--curve-secret", keys + "/relay.key", "--curve-allow", dir_ + "/relay-allows",
                  "--curve-server-key", keys + "/coordinator.pub"});
  ASSERT_FALSE(relayed.empty()) << ReadFile(dir_ + "/relay.log");
  const std::vector<std::string> to_relay = {"--curve-server-key", keys + "/relay.pub"};
  auto w = Worker(relayed, "allowed", With({"--curve-secret", keys + "/worker.key"}, to_relay));
  auto s = Worker(relayed, "stranger", With({"--curve-secret", keys + "/stranger.key"}, to_relay));
  ASSERT_EQ(c->Wait(120s), 0) << log();
  EXPECT_EQ(EsParams(run()), Reference());
  const std::string text = log();
  EXPECT_NE(text.find("worker allowed joined"), std::string::npos) << text;
  EXPECT_EQ(text.find("worker stranger joined"), std::string::npos) << text;
  relay->Signal(SIGINT);
  EXPECT_EQ(relay->Wait(10s), 0);
  // Its last words: "CURVE: A connection(s) allowed, D denied by key, ...".
  const std::string relay_log = ReadFile(dir_ + "/relay.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      relay_log, m, std::regex(R"(CURVE: (\d+) connection\(s\) allowed, (\d+) denied)")))
      << relay_log;
  EXPECT_GE(std::stoi(m[1]), 1) << relay_log;  // the allowed worker
  EXPECT_GE(std::stoi(m[2]), 1) << relay_log;  // the stranger, every time it tried
}

// A direct peer whose own routing id says it is a worker behind a relay
// would have its answers routed to that worker, and its results taken as
// that worker's: it is refused without an answer.
TEST_F(Relay, ADirectPeerUnderARelayedIdentityIsRefusedUnanswered) {
  auto c = Coordinator();
  ASSERT_FALSE(endpoint_.empty()) << log();
  zmq::context_t ctx(1);
  zmq::socket_t forger(ctx, zmq::socket_type::dealer);
  forger.set(zmq::sockopt::linger, 0);
  forger.set(zmq::sockopt::routing_id, proto::RelayedIdentity("relay", "victim"));
  forger.connect(endpoint_);
  wire::Hello hello;
  hello.set_worker_name("forger");
  hello.set_algorithm(wire::ALGO_ES);
  proto::Send(forger, nullptr, proto::MakeHeader(wire::HELLO, "", 1), hello);
  zmq::pollitem_t item{forger.handle(), 0, ZMQ_POLLIN, 0};
  EXPECT_FALSE(proto::PollIn(item, 2000)) << "the forger was answered";
  ASSERT_GE(WaitFor(dir_ + "/coordinator.log", "under a relayed worker's identity", 1, 10s), 0)
      << log();
  EXPECT_EQ(log().find("worker forger joined"), std::string::npos);
  auto w = Worker(endpoint_, "honest");  // the run itself goes on
  ASSERT_EQ(c->Wait(120s), 0) << log();
  EXPECT_EQ(EsParams(run()), Reference());
  EXPECT_GE(Rows(run()).back()["rejected"]["invalid"].get<int>(), 1);
}

// A relay carries A3C learners as well: a parameter server with a relay
// endpoint, one learner behind a relay, a short run to its end.
TEST_F(Relay, AnA3cLearnerBehindARelayPushesToTheEndOfTheRun) {
  Process server({"coordinator", "--algo", "a3c", "--bind", "tcp://127.0.0.1:*", "--relay-bind",
                  "tcp://127.0.0.1:*", "--out", run(), "--total-steps", "20000",
                  "--eval-every-steps", "0", "--quiet"},
                 dir_ + "/coordinator.log");
  relay_endpoint_ = WaitForFile(run() + "/relay-endpoint", 10s);
  ASSERT_FALSE(relay_endpoint_.empty()) << log();
  std::string relayed;
  auto relay = StartRelay("tcp://127.0.0.1:*", &relayed);
  ASSERT_FALSE(relayed.empty()) << ReadFile(dir_ + "/relay.log");
  auto learner = Worker(relayed, "learner", {"--algo", "a3c"});
  ASSERT_EQ(server.Wait(120s), 0) << log();
  const std::string text = log();
  EXPECT_NE(text.find("learner learner joined"), std::string::npos) << text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(\d+ pushes \((\d+) applied)"))) << text;
  EXPECT_GT(std::stoi(m[1]), 0) << text;
  EXPECT_NE(text.find("rejected messages: none"), std::string::npos) << text;
  EXPECT_EQ(learner->Wait(20s), 0);
}

// With no coordinator connected a relay queues nothing (a restarted one would
// get a flood of stale messages): what its workers send is dropped, counted
// and said, and the relay stops cleanly.
TEST_F(Relay, WithoutItsCoordinatorARelayDropsCountsAndSaysSo) {
  relay_endpoint_ = "tcp://127.0.0.1:1";  // nothing listens there
  std::string relayed;
  auto relay = StartRelay("tcp://127.0.0.1:*", &relayed);
  ASSERT_FALSE(relayed.empty()) << ReadFile(dir_ + "/relay.log");
  zmq::context_t ctx(1);
  zmq::socket_t worker(ctx, zmq::socket_type::dealer);
  worker.set(zmq::sockopt::linger, 0);
  worker.connect(relayed);
  for (uint64_t k = 0; k < 5; ++k) {
    proto::Send(worker, nullptr, proto::MakeHeader(wire::HEARTBEAT, "", k), wire::Heartbeat{});
  }
  std::this_thread::sleep_for(1s);
  relay->Signal(SIGINT);
  ASSERT_EQ(relay->Wait(10s), 0);
  EXPECT_NE(ReadFile(dir_ + "/relay.log").find("0 message(s) carried up, 0 down, 5 dropped"),
            std::string::npos)
      << ReadFile(dir_ + "/relay.log");
}

}  // namespace
}  // namespace strider
