// Liveness with real processes over real sockets and the default heartbeat
// (1 s): a SIGKILLed worker is presumed dead within a few seconds and its
// units are redone by the others; a SIGKILLed coordinator restarted with
// --resume on the same endpoint gets its original worker processes back, and
// the run ends bit-identical to an undisturbed one. The recovery times are
// printed and recorded as test properties.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/reference_run.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using namespace testing;  // tests/support/process.h and the other helpers

// From the committed walking policy, so that a kill lands mid-run; run.toml
// checkpoints every generation, so a resume starts where the kill struck.
// Long enough that the survivor alone cannot finish the run before the
// victim's silence (3 s) is noticed: on a quiet machine 8 generations could,
// and then nothing is presumed dead at all.
const std::vector<std::string> kRun =
    EsFlags({.seed = 3, .generations = 16, .init_from = kCommittedWalker, .population = 16});

// The time of day (s) in the spdlog stamp "[YYYY-mm-dd HH:MM:SS.mmm]" of the
// n-th line (from 1) holding `needle`; -1 if there is none.
double LogTime(const std::string& text, const std::string& needle, size_t n) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) == std::string::npos || --n > 0) continue;
    int h = 0, m = 0;
    double s = 0;
    if (std::sscanf(line.c_str(), "[%*d-%*d-%*d %d:%d:%lf]", &h, &m, &s) != 3) return -1;
    return h * 3600.0 + m * 60.0 + s;
  }
  return -1;
}

size_t Lines(const std::string& path) {
  const std::string m = ReadFile(path);
  return static_cast<size_t>(std::count(m.begin(), m.end(), '\n'));
}

std::string Config(const std::string& dir) {
  std::ofstream(dir + "/run.toml") << "checkpoint_every = 1\n";
  return dir + "/run.toml";
}

// The parameters of the undisturbed run.
std::string TrainLivenessReference() {
  const std::string dir = FreshDir("liveness-reference");
  Process ref(
      With({"train", "--workers", "1", "--quiet", "--out", dir, "--config", Config(dir)}, kRun),
      dir + "/log");
  EXPECT_EQ(ref.Wait(120s), 0) << ReadFile(dir + "/log");
  return EsParams(dir);
}

class Liveness : public ReferenceRunTest<TrainLivenessReference> {
 protected:
  void SetUp() override {
    dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    Config(dir_);
  }
  std::unique_ptr<Process> Coordinator(const std::string& bind, bool resume) {
    std::vector<std::string> args = {"coordinator", "--bind", bind,       "--quiet",
                                     "--out",       run(),    "--config", dir_ + "/run.toml"};
    if (resume) args.push_back("--resume");
    return std::make_unique<Process>(With(args, kRun), log());
  }
  std::unique_ptr<Process> Worker(const std::string& endpoint, const std::string& name) {
    return std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", endpoint, "--name", name},
        dir_ + "/" + name + ".log");
  }
  // The run's coordinator on a loopback port: coordinator_, listening at endpoint_.
  void StartOnLoopback() {
    coordinator_ = Coordinator("tcp://127.0.0.1:*", false);
    endpoint_ = testing::WaitForFile(run() + "/endpoint", 10s);
    ASSERT_FALSE(endpoint_.empty()) << ReadFile(log());
  }
  std::string run() const { return dir_ + "/run"; }
  std::string log() const { return dir_ + "/coordinator.log"; }
  std::string dir_;
  std::unique_ptr<Process> coordinator_;
  std::string endpoint_;
};

TEST_F(Liveness, KilledWorkerIsPresumedDeadWithinSecondsAndItsUnitsRedone) {
  ASSERT_NO_FATAL_FAILURE(StartOnLoopback());
  auto victim = Worker(endpoint_, "victim");
  auto survivor = Worker(endpoint_, "survivor");
  ASSERT_GE(WaitFor(log(), "worker survivor joined", 1, 20s), 0);
  ASSERT_GE(WaitFor(log(), "worker victim joined", 1, 20s), 0);
  ASSERT_GE(WaitFor(run() + "/metrics.jsonl", "\n", 1, 60s), 0);
  victim->Signal(SIGKILL);
  const size_t rows_at_kill = Lines(run() + "/metrics.jsonl");
  const double detected = WaitFor(log(), "presumed dead", 1, 20s);
  ASSERT_EQ(coordinator_->Wait(120s), 0) << ReadFile(log());
  EXPECT_GE(detected, 0) << "the run ended (" << Lines(run() + "/metrics.jsonl") << " generations, "
                         << rows_at_kill << " at the kill) without the victim presumed dead:\n"
                         << ReadFile(log());
  std::printf("worker SIGKILL -> presumed dead: %.2f s\n", detected);
  RecordProperty("worker_death_detected_ms", static_cast<int>(detected * 1000));
  EXPECT_GT(detected, 2.0);  // three silent heartbeat intervals of 1 s...
  EXPECT_LT(detected, 5.0);  // ...and not much more
  EXPECT_EQ(EsParams(run()), Reference());
}

// `strider train` starts a local worker that dies (SIGKILL here; the OOM
// killer, a crash) again under the same name, and the run ends as if nothing
// had happened.
TEST_F(Liveness, TrainStartsAKilledLocalWorkerAgainAndTheBitsHold) {
  Process train(
      With({"train", "--workers", "2", "--quiet", "--out", run(), "--config", dir_ + "/run.toml"},
           kRun),
      log());
  ASSERT_GE(WaitFor(run() + "/metrics.jsonl", "\n", 1, 60s), 0) << ReadFile(log());
  // Its children: the two local workers.
  const std::string children = ReadFile("/proc/" + std::to_string(train.pid()) + "/task/" +
                                        std::to_string(train.pid()) + "/children");
  std::istringstream in(children);
  pid_t victim = 0;
  ASSERT_TRUE(in >> victim) << "no children of strider train: '" << children << "'";
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  ASSERT_GE(WaitFor(log(), "started it again", 1, 10s), 0) << ReadFile(log());
  ASSERT_EQ(train.Wait(120s), 0) << ReadFile(log());
  EXPECT_NE(ReadFile(log()).find("was killed by signal 9"), std::string::npos) << ReadFile(log());
  EXPECT_EQ(EsParams(run()), Reference());
}

TEST_F(Liveness, WorkersRejoinACoordinatorKilledAndResumedOnTheSameEndpoint) {
  ASSERT_NO_FATAL_FAILURE(StartOnLoopback());
  auto a = Worker(endpoint_, "a");
  auto b = Worker(endpoint_, "b");
  ASSERT_GE(WaitFor(run() + "/metrics.jsonl", "\n", 3, 60s), 0) << ReadFile(log());
  coordinator_->Signal(SIGKILL);
  EXPECT_EQ(coordinator_->Wait(5s), -1);  // killed, not exited
  const size_t rows_at_kill = Lines(run() + "/metrics.jsonl");
  uint64_t resumed_from = 0;
  EsParams(run(), &resumed_from);
  EXPECT_LT(resumed_from, 16u);
  // Down long enough for the workers to notice (3 heartbeats) and back off.
  std::this_thread::sleep_for(5s);
  const auto restart = Clock::now();
  auto resumed = Coordinator(endpoint_, true);
  ASSERT_GE(WaitFor(log(), "worker a joined", 2, 30s), 0) << ReadFile(log());
  ASSERT_GE(WaitFor(log(), "worker b joined", 2, 30s), 0) << ReadFile(log());
  const double next_row = WaitFor(run() + "/metrics.jsonl", "\n", resumed_from + 1, 60s);
  ASSERT_EQ(resumed->Wait(120s), 0) << ReadFile(log());
  const double total = std::chrono::duration<double>(Clock::now() - restart).count();
  // From the resumed coordinator's first line to each worker's second HELLO.
  const std::string text = ReadFile(log());
  const double up = LogTime(text, "resumed run", 1);
  const double a_back = LogTime(text, "worker a joined", 2) - up;
  const double b_back = LogTime(text, "worker b joined", 2) - up;
  std::printf(
      "coordinator SIGKILL at %zu generations, resumed from generation %llu after 5 s down: "
      "worker a back %.2f s, worker b back %.2f s, next generation done %.2f s after the "
      "restart; the rest of the run %.2f s\n",
      rows_at_kill, static_cast<unsigned long long>(resumed_from), a_back, b_back, next_row, total);
  RecordProperty("rejoin_a_ms", static_cast<int>(a_back * 1000));
  RecordProperty("rejoin_b_ms", static_cast<int>(b_back * 1000));
  ASSERT_GE(up, 0) << text;
  EXPECT_GE(a_back, 0) << text;
  EXPECT_GE(b_back, 0) << text;
  EXPECT_LT(std::max(a_back, b_back), 7.0);  // the back-off ceiling (5 s) and a little
  EXPECT_EQ(a->Wait(20s), 0);                // the original processes finished the run
  EXPECT_EQ(b->Wait(20s), 0);
  uint64_t g = 0;
  EXPECT_EQ(EsParams(run(), &g), Reference());
  EXPECT_EQ(g, 16u);
  EXPECT_EQ(Lines(run() + "/metrics.jsonl"), 16u);  // no generation listed twice
}

}  // namespace
// A worker whose process was stopped (SIGSTOP, a suspended laptop) for longer
// than --give-up-after-ms does not give up the moment it runs again: only the
// time it ran counts. Both kinds of worker, pointed at an endpoint where no
// server listens: each is stopped for 7 s with a 5 s give-up, runs on after
// SIGCONT, and gives up once it has run about 5 s in all (1 s before the stop,
// one heartbeat of the gap, 3 s after it).
TEST(Suspended, AStoppedWorkerCountsOnlyTheTimeItRanTowardsGivingUp) {
  const std::string dir = FreshDir("suspended-worker");
  const std::string nowhere = "tcp://127.0.0.1:9";  // discard: nothing listens there
  std::vector<std::unique_ptr<Process>> workers;
  for (const std::string algo : {"es", "a3c"}) {
    workers.push_back(std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", nowhere, "--algo", algo, "--name", algo,
                                 "--give-up-after-ms", "5000"},
        dir + "/" + algo + ".log"));
  }
  std::this_thread::sleep_for(1s);
  for (auto& w : workers) w->Signal(SIGSTOP);
  std::this_thread::sleep_for(7s);
  for (auto& w : workers) w->Signal(SIGCONT);
  const auto resumed = Clock::now();
  for (auto& w : workers) EXPECT_EQ(w->Wait(1500ms), -1) << "gave up at once after SIGCONT";
  for (size_t k = 0; k < workers.size(); ++k) {
    const std::string log = ReadFile(dir + "/" + (k == 0 ? "es" : "a3c") + ".log");
    EXPECT_EQ(workers[k]->Wait(15s), 1) << log;
  }
  const double after = std::chrono::duration<double>(Clock::now() - resumed).count();
  EXPECT_GE(after, 2.0);
  for (const char* algo : {"es", "a3c"}) {
    const std::string log = ReadFile(dir + "/" + algo + ".log");
    EXPECT_NE(log.find("did not run for"), std::string::npos) << log;
    EXPECT_NE(log.find("giving up"), std::string::npos) << log;
  }
}

}  // namespace strider
