// `strider bench load` in small: a real coordinator process against 20
// simulated workers over real sockets, population 1,000, 2 generations. Every
// generation completes and nothing is dropped: every unit the coordinator
// sent arrived and was answered, no message was rejected, no unit reassigned.
#include <gtest/gtest.h>

#include "bench/load_bench.h"
#include "tests/process.h"

namespace strider {
namespace {

TEST(LoadBench, TwentyWorkersPopulationThousandCompleteWithNothingDropped) {
  bench::LoadBenchOptions o;
  o.strider_binary = STRIDER_BINARY;
  o.workers = 20;
  o.threads = 2;
  o.population = 1000;
  o.generations = 2;
  o.run_dir = testing::FreshDir("load-bench");
  o.timeout_seconds = 120;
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
  EXPECT_GT(r->peak_rss_kb, 1000);               // the coordinator's, not zero
  EXPECT_GT(r->bytes_out_median, 20 * 11000.0);  // the parameters once per worker and generation
  EXPECT_GE(r->messages_in_per_generation, 2 * 250.0);  // a result and a request per unit
}

}  // namespace
}  // namespace strider
