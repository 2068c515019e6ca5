// The committed ES and A3C policies still walk: `strider evaluate` on it, as a user
// would run it, over held-out seeds. A change to the environment, the policy
// network or the checkpoint format that breaks it fails here.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace {

// Runs `strider ARGS`; returns its output, stderr after stdout.
std::string RunStrider(const std::string& args, int* status) {
  const strider::testing::CommandOutput r = strider::testing::RunStriderCommand(args);
  *status = r.exit_code;
  return r.out + r.err;
}

TEST(TrainedPolicy, CommittedEsWalkerScoresAboveThreeHundred) {
  int status = 0;
  const std::string out = RunStrider("evaluate " + std::string(STRIDER_SOURCE_DIR) +
                                         "/policies/es_bipedal_walker.pb --episodes 10 --threads 2",
                                     &status);
  ASSERT_EQ(status, 0) << out;
  const size_t at = out.find(" mean=");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_GE(std::stod(out.substr(at + 6)), 300.0) << out;
}

TEST(TrainedPolicy, CommittedA3cWalkerScoresAboveThreeHundred) {
  int status = 0;
  const std::string out =
      RunStrider("evaluate " + std::string(STRIDER_SOURCE_DIR) +
                     "/policies/a3c_bipedal_walker.pb --episodes 10 --threads 2",
                 &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("A3C"), std::string::npos) << out;
  const size_t at = out.find(" mean=");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_GE(std::stod(out.substr(at + 6)), 300.0) << out;
}

TEST(TrainedPolicy, EvaluateRefusesATruncatedCheckpointWithAClearError) {
  const std::string bad = ::testing::TempDir() + "/truncated.pb";
  {
    FILE* in = std::fopen(
        (std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb").c_str(), "rb");
    ASSERT_NE(in, nullptr);
    char buf[1000];
    const size_t n = std::fread(buf, 1, sizeof buf, in);
    std::fclose(in);
    FILE* out = std::fopen(bad.c_str(), "wb");
    std::fwrite(buf, 1, n, out);
    std::fclose(out);
  }
  int status = 0;
  const std::string out = RunStrider("evaluate " + bad, &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("checkpoint"), std::string::npos) << out;
}

}  // namespace
