// `strider health`, the liveness probe, against real processes: a stale or
// missing health file fails the probe with the reason. A worker stopped with
// SIGSTOP fails the probe within --max-age while its coordinator's still
// passes, and passes again once it is continued; the A3C parameter server
// beats too (the health file alone: tests/run/health_file_test.cc).
#include <sys/stat.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;

// `strider health FILE --max-age S`'s exit code; its output in `log`.
int Probe(const std::string& file, const std::string& log, int max_age = 3) {
  Process p({"health", file, "--max-age", std::to_string(max_age)}, log);
  return p.Wait(20s);
}

// Whether the probe passes within `tries` attempts 100 ms apart.
bool ProbePassesWithin(const std::string& file, const std::string& log, int tries) {
  for (int i = 0; i < tries; ++i) {
    std::this_thread::sleep_for(100ms);
    if (Probe(file, log) == 0) return true;
  }
  return false;
}

TEST(HealthProbe, AStoppedWorkerFailsTheProbeWhileItsCoordinatorPasses) {
  const std::string dir = FreshDir("health-probe");
  Process coordinator({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out",
                       dir + "/run", "--seed", "5", "--generations", "100000", "--population", "8",
                       "--eval-every", "0", "--health-file", dir + "/coordinator.health"},
                      dir + "/coordinator.log");
  const std::string endpoint = WaitForFile(dir + "/run/endpoint", 20s);
  ASSERT_FALSE(endpoint.empty()) << ReadFile(dir + "/coordinator.log");
  Process worker(
      {"worker", "--connect", endpoint, "--name", "w", "--health-file", dir + "/worker.health"},
      dir + "/worker.log");
  ASSERT_GE(WaitFor(dir + "/coordinator.log", "(1 connected)", 1, 30s), 0)
      << ReadFile(dir + "/coordinator.log");
  ASSERT_FALSE(WaitForFile(dir + "/worker.health", 10s).empty()) << ReadFile(dir + "/worker.log");
  EXPECT_EQ(Probe(dir + "/worker.health", dir + "/probe-1.log"), 0)
      << ReadFile(dir + "/probe-1.log");
  EXPECT_NE(ReadFile(dir + "/probe-1.log").find("healthy"), std::string::npos);
  EXPECT_EQ(Probe(dir + "/coordinator.health", dir + "/probe-2.log"), 0)
      << ReadFile(dir + "/probe-2.log");

  worker.Signal(SIGSTOP);  // its loop no longer turns
  std::this_thread::sleep_for(4500ms);
  EXPECT_EQ(Probe(dir + "/worker.health", dir + "/probe-3.log"), 1);
  const std::string stale = ReadFile(dir + "/probe-3.log");
  EXPECT_NE(stale.find("last refreshed"), std::string::npos) << stale;
  EXPECT_NE(stale.find("stuck"), std::string::npos) << stale;
  EXPECT_EQ(Probe(dir + "/coordinator.health", dir + "/probe-4.log"), 0)
      << ReadFile(dir + "/probe-4.log");

  worker.Signal(SIGCONT);
  EXPECT_TRUE(ProbePassesWithin(dir + "/worker.health", dir + "/probe-5.log", 50))
      << ReadFile(dir + "/probe-5.log");

  coordinator.Signal(SIGINT);
  EXPECT_EQ(coordinator.Wait(60s), 0) << ReadFile(dir + "/coordinator.log");
  worker.Signal(SIGINT);
  EXPECT_EQ(worker.Wait(30s), 0) << ReadFile(dir + "/worker.log");
  // An exited process's file ages like a stuck one's.
  Age(dir + "/coordinator.health", 10);
  EXPECT_EQ(Probe(dir + "/coordinator.health", dir + "/probe-6.log"), 1);
  EXPECT_EQ(Probe(dir + "/nothing.health", dir + "/probe-7.log"), 1);
  EXPECT_NE(ReadFile(dir + "/probe-7.log").find("no health file"), std::string::npos);
}

TEST(HealthProbe, TheA3cParameterServerBeats) {
  const std::string dir = FreshDir("health-a3c");
  Process server({"coordinator", "--algo", "a3c", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out",
                  dir + "/run", "--seed", "5", "--health-file", dir + "/server.health"},
                 dir + "/server.log");
  ASSERT_FALSE(WaitForFile(dir + "/server.health", 20s).empty()) << ReadFile(dir + "/server.log");
  Age(dir + "/server.health", 50);
  EXPECT_TRUE(ProbePassesWithin(dir + "/server.health", dir + "/probe.log", 30))
      << ReadFile(dir + "/probe.log");
  server.Signal(SIGINT);
  EXPECT_EQ(server.Wait(60s), 0) << ReadFile(dir + "/server.log");
}

}  // namespace
}  // namespace strider
