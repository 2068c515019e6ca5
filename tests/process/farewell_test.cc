// The end of a run (coordinator/farewell.h), with a real coordinator and a
// real worker over real sockets, and a peer scripted in the test that plays
// a worker whose BYE was lost: it lets the first BYE go unanswered and speaks
// again (a heartbeat), and must be told BYE once more; a peer that never
// answers holds the coordinator's exit for at most the farewell window (2
// heartbeats); and real workers answer BYE with BYE, so that a run whose
// workers are all alive ends without waiting out the window.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>

#include "tests/support/es_run.h"
#include "tests/support/process.h"
#include "tests/support/rogue_client.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;

const std::vector<std::string> kRun = {
    "--seed", "3", "--generations", "3", "--population", "8", "--eval-every", "0", "--quiet"};

// "told N worker(s) the run is over: A answered[, L more BYE(s) ...]".
struct Told {
  int told = -1, answered = -1, late = 0;
};
Told ReadTold(const std::string& log) {
  std::smatch m;
  Told t;
  if (std::regex_search(log, m,
                        std::regex(R"(told (\d+) worker\(s\) the run is over: (\d+) answered)"))) {
    t.told = std::stoi(m[1]);
    t.answered = std::stoi(m[2]);
  }
  if (std::regex_search(log, m, std::regex(R"((\d+) more BYE\(s\) in answer to others)"))) {
    t.late = std::stoi(m[1]);
  }
  return t;
}

// A run of a real coordinator and a real worker, with a scripted peer
// registered beside them that takes no work and heartbeats until the run is
// over (its first BYE).
struct RunWithPeer {
  std::string dir, endpoint;
  std::unique_ptr<Process> coordinator, worker;
  std::unique_ptr<Rogue> peer;
  std::string log() const { return ReadFile(dir + "/coordinator.log"); }
};
void StartRunWithPeer(const std::string& name, RunWithPeer* r) {
  r->dir = FreshDir(name);
  r->coordinator = StartCoordinator(r->dir, kRun, &r->endpoint);
  ASSERT_FALSE(r->endpoint.empty()) << r->log();
  r->peer = std::make_unique<Rogue>(r->endpoint);
  wire::Welcome welcome;
  Register(*r->peer, &welcome);
  r->worker = StartWorker(r->dir, r->endpoint, "real");
}
bool HeartbeatUntilBye(Rogue& peer) {
  std::string body;
  for (int k = 0; k < 600; ++k) {
    peer.Send(wire::HEARTBEAT, wire::Heartbeat{});
    if (peer.Expect(wire::BYE, &body, 200ms)) return true;
  }
  return false;
}

TEST(Farewell, APeerThatMissedItsByeIsToldAgainWhenItSpeaks) {
  RunWithPeer r;
  ASSERT_NO_FATAL_FAILURE(StartRunWithPeer("farewell-missed", &r));
  Rogue& peer = *r.peer;
  ASSERT_TRUE(HeartbeatUntilBye(peer)) << r.log();
  std::string body;
  // The first BYE "lost": unanswered. It speaks again and is told again.
  peer.Send(wire::HEARTBEAT, wire::Heartbeat{});
  EXPECT_TRUE(peer.Expect(wire::BYE, &body, 1500ms)) << r.log();
  peer.Send(wire::BYE, wire::Bye{});
  ASSERT_EQ(r.coordinator->Wait(10s), 0) << r.log();
  EXPECT_EQ(r.worker->Wait(10s), 0) << ReadFile(r.dir + "/real.log");
  const Told t = ReadTold(r.log());
  EXPECT_EQ(t.told, 2) << r.log();
  EXPECT_EQ(t.answered, 2);  // the real worker, and the peer at last
  EXPECT_GE(t.late, 1);
}

TEST(Farewell, APeerThatNeverAnswersHoldsTheExitForAtMostTheWindow) {
  RunWithPeer r;
  ASSERT_NO_FATAL_FAILURE(StartRunWithPeer("farewell-silent", &r));
  ASSERT_TRUE(HeartbeatUntilBye(*r.peer)) << r.log();
  // Silent from here on: the coordinator exits once its window (2 s with the
  // default 1 s heartbeat) has passed, and says who did not answer.
  ASSERT_EQ(r.coordinator->Wait(15s), 0) << r.log();
  EXPECT_EQ(r.worker->Wait(10s), 0);
  const Told t = ReadTold(r.log());
  EXPECT_EQ(t.told, 2) << r.log();
  EXPECT_EQ(t.answered, 1);
}

// Real workers answer BYE with BYE. (Messages they had in flight when the
// run ended, a last work request or result, are answered with BYE too: the
// log's "more BYE(s)" may be non-zero.)
TEST(Farewell, RealWorkersAnswerTheirBye) {
  const std::string dir = FreshDir("farewell-real");
  std::string endpoint;
  auto c = StartCoordinator(dir, kRun, &endpoint);
  ASSERT_FALSE(endpoint.empty());
  auto a = StartWorker(dir, endpoint, "a");
  auto b = StartWorker(dir, endpoint, "b");
  ASSERT_EQ(c->Wait(60s), 0) << ReadFile(dir + "/coordinator.log");
  EXPECT_EQ(a->Wait(10s), 0);
  EXPECT_EQ(b->Wait(10s), 0);
  const Told t = ReadTold(ReadFile(dir + "/coordinator.log"));
  EXPECT_EQ(t.told, 2) << ReadFile(dir + "/coordinator.log");
  EXPECT_EQ(t.answered, 2);
}

}  // namespace
}  // namespace strider
