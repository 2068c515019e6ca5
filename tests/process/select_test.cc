// `strider select` as a user runs it on a run folder: every checkpoint but
// latest.pb (and a damaged one, skipped and named) is scored on the same fresh validation episodes,
// the best is the one with the highest mean (the same mean `strider evaluate` gives it on those
// seeds), --out holds its bytes; test seeds and a mix of normal and hardcore checkpoints are
// refused with exit 2.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/es_seeds.h"
#include "tests/support/process.h"

namespace strider {
namespace {

namespace fs = std::filesystem;

const std::string kPolicies = std::string(STRIDER_SOURCE_DIR) + "/policies/";

testing::CommandOutput Strider(const std::string& args) { return testing::RunStriderCommand(args); }

// The table's rows: checkpoint file -> mean.
std::map<std::string, double> Means(const std::string& table) {
  std::map<std::string, double> means;
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0 || line.rfind("| checkpoint", 0) == 0) continue;
    const size_t a = line.find(" | ", 2);
    means[line.substr(2, a - 2)] = std::stod(line.substr(a + 3));
  }
  return means;
}

TEST(Select, PicksTheBestCheckpointOfARunOnFreshValidationSeedsAndCopiesIt) {
  // A run folder of two walkers and the latest.pb a run also writes.
  const std::string run = testing::FreshDir("select-run");
  fs::create_directories(run + "/checkpoints");
  fs::copy_file(kPolicies + "es_bipedal_walker.pb", run + "/checkpoints/gen-000001.pb");
  fs::copy_file(kPolicies + "a3c_bipedal_walker.pb", run + "/checkpoints/gen-000002.pb");
  fs::copy_file(kPolicies + "es_bipedal_walker.pb", run + "/checkpoints/latest.pb");
  // A damaged checkpoint is skipped and named; the others are still scored.
  const std::string damaged = run + "/checkpoints/gen-000003.pb";
  std::ofstream(damaged) << testing::ReadFile(kPolicies + "es_bipedal_walker.pb").substr(0, 500);
  const std::string out = run + "/picked.pb";

  const testing::CommandOutput r =
      Strider("select " + run + " --episodes 3 --threads 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("validation seeds no run's evaluations use"), std::string::npos) << r.err;
  const std::map<std::string, double> means = Means(r.out);
  ASSERT_EQ(means.size(), 2u) << r.out;  // latest.pb is not a candidate
  const std::string first = run + "/checkpoints/gen-000001.pb";
  const std::string second = run + "/checkpoints/gen-000002.pb";
  ASSERT_TRUE(means.count(first) && means.count(second)) << r.out;
  const std::string best = means.at(first) >= means.at(second) ? first : second;
  EXPECT_NE(r.out.find("best: " + best), std::string::npos) << r.out;
  EXPECT_EQ(testing::ReadFile(out), testing::ReadFile(best));
  EXPECT_NE(r.out.find("skipped 1 checkpoint(s) that could not be read: " + damaged),
            std::string::npos)
      << r.out;

  // The same mean as `strider evaluate` on the same seeds.
  const uint64_t s = common::SelectionEnvSeed(0);
  const testing::CommandOutput e = Strider("evaluate " + best + " --threads 2 --jsonl --seeds " +
                                           std::to_string(s) + ":" + std::to_string(s + 3));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  double sum = 0;
  int n = 0;
  std::istringstream rows(e.out);
  for (std::string line; std::getline(rows, line); ++n)
    sum += nlohmann::json::parse(line)["ret"].get<double>();
  ASSERT_EQ(n, 3);
  EXPECT_NEAR(means.at(best), sum / 3, 0.0051);  // the table prints two decimals
}

TEST(Select, RefusesSeedsOutsideTheValidationRange) {
  for (const char* seeds : {"2147483648:2147483650", "5:7", "1073741823:1073741825"}) {
    const testing::CommandOutput r =
        Strider("select " + kPolicies + "es_bipedal_walker.pb --seeds " + std::string(seeds));
    EXPECT_EQ(r.exit_code, 2) << seeds;
    EXPECT_NE(r.err.find("is not inside the validation range"), std::string::npos) << r.err;
  }
  const testing::CommandOutput missing = Strider("select /nonexistent/run");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("neither a run folder nor a checkpoint file"), std::string::npos)
      << missing.err;
}

TEST(Select, RefusesToRankNormalAgainstHardcoreCheckpoints) {
  const testing::CommandOutput r = Strider("select " + kPolicies + "es_bipedal_walker.pb " +
                                           kPolicies + "es_hardcore_walker.pb --episodes 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("add --hardcore"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace strider
