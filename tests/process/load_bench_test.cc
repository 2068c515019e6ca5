// `strider bench load` in small: a real coordinator process against 20
// simulated workers over real sockets, population 1,000, 2 generations. Every
// generation completes and nothing is dropped: every unit the coordinator
// sent arrived and was answered, no message was rejected, no unit reassigned.
#include <sys/resource.h>

#include <gtest/gtest.h>

#include "bench/hoard_bench.h"
#include "bench/load_bench.h"
#include "tests/support/process.h"

namespace strider {
namespace {

// Two generations of the load benchmark in a fresh folder, at most 2
// minutes: `population` episodes a generation for `workers` simulated
// workers on `threads` threads.
bench::LoadBenchOptions TwoGenerations(const std::string& dir_name, int workers, int threads,
                                       int population) {
  bench::LoadBenchOptions o;
  o.strider_binary = STRIDER_BINARY;
  o.generations = 2;
  o.run_dir = testing::FreshDir(dir_name);
  o.timeout_seconds = 120;
  o.workers = workers;
  o.threads = threads;
  o.population = population;
  return o;
}

TEST(LoadBench, TwentyWorkersPopulationThousandCompleteWithNothingDropped) {
  const bench::LoadBenchOptions o =
      TwoGenerations("load-bench", /*workers=*/20, /*threads=*/2, /*population=*/1000);
  const auto r = bench::RunLoadBench(o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->coordinator_exit, 0) << testing::ReadFile(o.run_dir + "/coordinator.log");
  EXPECT_EQ(r->generations_completed, 2);
  EXPECT_EQ(r->units_per_generation, 250);
  EXPECT_GE(r->units_sent, 2u * 250u);
  EXPECT_EQ(r->units_received, r->units_sent);
  EXPECT_EQ(r->results_sent, r->units_received);
  EXPECT_EQ(r->rejected, 0u);
  EXPECT_EQ(r->reassigned, 0u);
  EXPECT_EQ(r->refused_by_coordinator, 0u);
  EXPECT_TRUE(r->problems.empty()) << r->problems.front();
  EXPECT_GT(r->peak_rss_kb, 1000);  // the coordinator's, not zero
  EXPECT_GT(r->cpu_seconds, 0.0);   // the coordinator's CPU time, read at its exit
  EXPECT_EQ(r->most_workers, 20);
  EXPECT_EQ(r->full_generations, 2);  // the coordinator waited for all 20 (--wait-workers)
  EXPECT_GT(r->bytes_out_median, 20 * 11000.0);  // the parameters once per worker and generation
  EXPECT_GE(r->messages_in_per_generation, 2 * 250.0);  // a result and a request per unit
}

// Spread over simulator processes: 30 simulated workers, at most 10 a
// process, run in 3 `strider bench load-sim` children whose counts add up.
TEST(LoadBench, ThirtyWorkersInThreeSimulatorProcessesCompleteWithNothingDropped) {
  bench::LoadBenchOptions o =
      TwoGenerations("load-bench-spread", /*workers=*/30, /*threads=*/3, /*population=*/400);
  o.sims_per_process = 10;
  const auto r = bench::RunLoadBench(o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->sim_processes, 3);
  EXPECT_EQ(r->generations_completed, 2);
  EXPECT_GE(r->units_sent, 2u * 100u);
  EXPECT_EQ(r->units_received, r->units_sent);
  EXPECT_EQ(r->results_sent, r->units_received);
  EXPECT_TRUE(r->problems.empty()) << r->problems.front();
  for (int k = 0; k < 3; ++k) {
    bench::SimCounts c;
    EXPECT_TRUE(bench::ParseSimCounts(
        testing::ReadFile(o.run_dir + "/sim-" + std::to_string(k) + ".json"), &c));
    EXPECT_GT(c.messages_out, 10u);  // its 10 workers' HELLOs at least
    EXPECT_EQ(c.error, "");
  }
}

// Through relays: 30 simulated workers behind 3 `strider relay` processes
// (one simulator process each); the coordinator sees all 30 and nothing is
// dropped on the way through.
TEST(LoadBench, ThirtyWorkersBehindThreeRelaysCompleteWithNothingDropped) {
  bench::LoadBenchOptions o =
      TwoGenerations("load-bench-relays", /*workers=*/30, /*threads=*/3, /*population=*/400);
  o.relays = 3;
  o.coordinator_nice = 5;  // through nice(1): the same pid, its memory still read
  const auto r = bench::RunLoadBench(o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->relays, 3);
  EXPECT_EQ(r->sim_processes, 3);
  EXPECT_EQ(r->generations_completed, 2);
  EXPECT_EQ(r->most_workers, 30);
  EXPECT_EQ(r->units_received, r->units_sent);
  EXPECT_EQ(r->results_sent, r->units_received);
  EXPECT_TRUE(r->problems.empty()) << r->problems.front();
  EXPECT_GT(r->relay_peak_rss_kb, 1000);  // read from the running relays
  for (int k = 0; k < 3; ++k) {
    EXPECT_NE(testing::ReadFile(o.run_dir + "/relay-" + std::to_string(k) + ".log")
                  .find("relay: stopping"),
              std::string::npos)
        << k;  // each was stopped (SIGTERM), not killed
  }
}

// A limit the benchmark cannot raise stops it at once, naming the limit:
// with a hard open-file limit of 200 (this test's process only), the
// coordinator could hold 136 peers, not 500.
TEST(LoadBench, MoreWorkersThanTheOpenFileLimitAllowsStopWithTheLimitNamed) {
  rlimit l{200, 200};
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &l), 0);
  bench::LoadBenchOptions o;
  o.strider_binary = STRIDER_BINARY;
  o.workers = 500;
  o.run_dir = testing::FreshDir("load-bench-limit");
  const auto r = bench::RunLoadBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("open-file limit 200 (hard limit 200) holds 136 peers"),
            std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("ulimit -Hn"), std::string::npos) << r.status().message();
  EXPECT_TRUE(testing::ReadFile(o.run_dir + "/endpoint").empty());  // no coordinator started
}

// `strider bench load --hoarders` in small: 50 peers that ask for 2 units
// each and never answer, registered before 2 real workers. Each gets one
// unit (on probation), holds it through generation 0 and gets nothing more;
// the run ends bit-identical to the clean one, no lease (15 s) holds it up.
TEST(LoadBench, FiftyHoardersBesideTwoWorkersGetOneUnitEachAndChangeNothing) {
  bench::HoardBenchOptions o;
  o.strider_binary = STRIDER_BINARY;
  o.hoarders = 50;
  o.threads = 2;
  o.population = 64;
  o.generations = 4;
  o.run_dir = testing::FreshDir("hoard-bench");
  o.timeout_seconds = 120;
  const auto r = bench::RunHoardBench(o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->problems.empty()) << r->problems.front();
  ASSERT_EQ(r->hoarded.size(), 1u);
  const bench::HoardRun& h = r->hoarded[0];
  EXPECT_TRUE(r->identical);
  EXPECT_EQ(h.hoarders_registered, 50);
  EXPECT_EQ(h.units_to_hoarders, 50u);
  EXPECT_EQ(h.no_room, 50);
  EXPECT_LT(h.seconds, r->clean[0].seconds + 10) << "clean " << r->clean[0].seconds << " s";
  EXPECT_LT(h.peak_rss_kb, 100 * 1024);
}

}  // namespace
}  // namespace strider
