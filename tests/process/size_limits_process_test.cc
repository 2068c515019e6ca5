// `strider train` refuses a network too large for a message before anything
// starts, for both algorithms: exit 2, the limit named, no checkpoints folder
// (the sizes and limits alone: tests/config/size_limits_test.cc).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;

// The refusal comes before anything starts: no run folder files, exit 2.
TEST(SizeLimits, TrainRefusesATooLargeNetworkBeforeStarting) {
  const std::string dir = testing::FreshDir("too-large");
  std::ofstream(dir + "/big.toml") << "hidden = [4096, 4096]\n";
  for (const std::string algo : {"es", "a3c"}) {
    const std::string run = dir + "/" + algo;
    testing::Process p({"train", "--algo", algo, "--config", dir + "/big.toml", "--out", run},
                       dir + "/" + algo + ".log");
    EXPECT_EQ(p.Wait(30s), 2);
    const std::string out = testing::ReadFile(dir + "/" + algo + ".log");
    EXPECT_NE(out.find("limit on a message"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(run + "/checkpoints")) << algo;
  }
}

}  // namespace
}  // namespace strider
