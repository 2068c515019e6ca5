// A coordinator that holds at most --max-peers workers, with real processes
// over real sockets: with --max-peers 2 and three workers, the run completes
// with two; the third's HELLO is refused as "full" (counted in metrics.jsonl's
// "rejected", logged once with what to do) and that worker exits with code 2,
// saying why. The descriptor limit it starts from is logged.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;

TEST(MaxPeers, ThirdWorkerBeyondMaxPeersTwoIsRefusedAndTheRunCompletesWithTwo) {
  const std::string dir = FreshDir("max-peers");
  std::ofstream(dir + "/fast.toml") << "heartbeat_ms = 100\nlease_ms = 3000\n";
  Process coordinator({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir,
                       "--config", dir + "/fast.toml", "--max-peers", "2", "--seed", "7",
                       "--generations", "8", "--population", "24", "--eval-every", "0"},
                      dir + "/coordinator.log");
  const std::string endpoint = WaitForFile(dir + "/endpoint", 10s);
  ASSERT_FALSE(endpoint.empty()) << ReadFile(dir + "/coordinator.log");
  auto worker = [&](const std::string& name) {
    return std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", endpoint, "--name", name},
        dir + "/" + name + ".log");
  };
  auto a = worker("a");
  auto b = worker("b");
  ASSERT_GE(WaitFor(dir + "/coordinator.log", "(2 connected)", 1, 30s), 0)
      << ReadFile(dir + "/coordinator.log");
  auto c = worker("c");
  EXPECT_EQ(c->Wait(30s), 2) << ReadFile(dir + "/c.log");
  const std::string c_log = ReadFile(dir + "/c.log");
  EXPECT_NE(c_log.find("the server is full"), std::string::npos) << c_log;
  EXPECT_NE(c_log.find("--max-peers"), std::string::npos) << c_log;

  ASSERT_EQ(coordinator.Wait(120s), 0) << ReadFile(dir + "/coordinator.log");
  EXPECT_EQ(a->Wait(20s), 0);
  EXPECT_EQ(b->Wait(20s), 0);
  const std::string log = ReadFile(dir + "/coordinator.log");
  EXPECT_NE(log.find("holds at most 2 workers (--max-peers)"), std::string::npos) << log;
  EXPECT_NE(log.find("open-file limit"), std::string::npos) << log;
  EXPECT_NE(log.find("refused 1 new worker(s) since the last report"), std::string::npos) << log;
  EXPECT_EQ(Count(log, "joined"), 2u) << log;

  std::istringstream rows(ReadFile(dir + "/metrics.jsonl"));
  std::string line, last;
  int n = 0;
  while (std::getline(rows, line)) {
    last = line;
    ++n;
    EXPECT_LE(nlohmann::json::parse(line)["workers"].get<int>(), 2) << line;
  }
  EXPECT_EQ(n, 8);
  const auto j = nlohmann::json::parse(last);
  EXPECT_GE(j["rejected"]["full"].get<int>(), 1) << last;
}

// `strider train --max-peers` holds its limit too: of its two local workers
// one is refused, and the run completes with the other.
TEST(MaxPeers, TrainWithMaxPeersOneCompletesWithOneOfItsTwoWorkers) {
  const std::string dir = FreshDir("max-peers-train");
  Process train({"train", "--workers", "2", "--max-peers", "1", "--quiet", "--out", dir + "/run",
                 "--seed", "7", "--generations", "4", "--population", "16", "--eval-every", "0"},
                dir + "/train.log");
  ASSERT_EQ(train.Wait(120s), 0) << ReadFile(dir + "/train.log");
  const std::string log = ReadFile(dir + "/train.log");
  EXPECT_NE(log.find("holds at most 1 workers (--max-peers)"), std::string::npos) << log;
  EXPECT_EQ(Count(log, "joined ("), 1u) << log;
  std::istringstream rows(ReadFile(dir + "/run/metrics.jsonl"));
  std::string line;
  int n = 0;
  while (std::getline(rows, line)) {
    ++n;
    EXPECT_LE(nlohmann::json::parse(line)["workers"].get<int>(), 1) << line;
  }
  EXPECT_EQ(n, 4);
}

}  // namespace
}  // namespace strider
