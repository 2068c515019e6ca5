// strider inspect, run as a user would, on both algorithms' committed
// checkpoints: which algorithm and terrain, the parameter count of the
// network the config implies, and the same hashes on every read; a
// truncated copy is refused with exit code 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "app/exit_codes.h"
#include "tests/support/process.h"

namespace {

using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

const std::string kPolicies = std::string(STRIDER_SOURCE_DIR) + "/policies/";

std::string Inspect(const std::string& path, const std::string& log, int* rc) {
  Process p({"inspect", path}, log);
  EXPECT_TRUE(p.started());
  *rc = p.Wait(std::chrono::seconds(30));
  return ReadFile(log);
}

TEST(Inspect, BothAlgorithmsCheckpoints) {
  const std::string dir = FreshDir("inspect");
  int rc = -1;
  const std::string es = Inspect(kPolicies + "es_bipedal_walker.pb", dir + "/es.log", &rc);
  ASSERT_EQ(rc, 0) << es;
  EXPECT_NE(es.find("algorithm es\nenv BipedalWalker-v3\npolicy mlp, history 1, hidden [40, 40]\n"),
            std::string::npos)
      << es;
  EXPECT_NE(es.find("params 2804 fnv1a64 "), std::string::npos) << es;
  const std::string a3c = Inspect(kPolicies + "a3c_bipedal_walker.pb", dir + "/a3c.log", &rc);
  ASSERT_EQ(rc, 0) << a3c;
  EXPECT_NE(
      a3c.find("algorithm a3c\nenv BipedalWalker-v3\npolicy mlp, history 1, hidden [64, 64]\n"),
      std::string::npos)
      << a3c;
  EXPECT_NE(a3c.find("params 11849 fnv1a64 "), std::string::npos) << a3c;
  EXPECT_NE(a3c.find("pushes applied "), std::string::npos) << a3c;
  EXPECT_EQ(Inspect(kPolicies + "a3c_bipedal_walker.pb", dir + "/again.log", &rc), a3c);
}

TEST(Inspect, ATruncatedCheckpointIsRefused) {
  const std::string dir = FreshDir("inspect-bad");
  const std::string bytes = ReadFile(kPolicies + "a3c_bipedal_walker.pb");
  std::ofstream(dir + "/cut.pb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  int rc = -1;
  const std::string out = Inspect(dir + "/cut.pb", dir + "/log", &rc);
  EXPECT_EQ(rc, strider::app::kExitFailed) << out;  // damaged: as train and evaluate refuse it
  EXPECT_NE(out.find("strider inspect: "), std::string::npos) << out;
}

}  // namespace
