// strider plot, run as a user would: learning curves from a small
// metrics.jsonl into a PNG (signature and IHDR size checked), and clear
// failures for a missing or garbled metrics file.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace {

namespace fs = std::filesystem;
using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

int RunStrider(const std::vector<std::string>& args, const std::string& log) {
  Process p(args, log);
  EXPECT_TRUE(p.started());
  return p.Wait(std::chrono::seconds(60));
}

void WriteMetrics(const std::string& dir) {
  std::ofstream out(dir + "/metrics.jsonl");
  for (int g = 0; g < 6; ++g) {
    out << "{\"generation\":" << g << ",\"mean_return\":" << -50 + 20 * g
        << ",\"max_return\":" << -20 + 25 * g << ",\"min_return\":" << -100 + 10 * g
        << ",\"eval_return\":" << (g % 2 == 0 ? std::to_string(-40 + 22 * g) : "null")
        << ",\"env_steps_total\":" << 100000 * (g + 1) << ",\"elapsed_seconds\":" << 2.5 * (g + 1)
        << "}\n";
  }
}

uint32_t BigEndian(const std::string& s, size_t at) {
  return (uint32_t{static_cast<uint8_t>(s[at])} << 24) |
         (uint32_t{static_cast<uint8_t>(s[at + 1])} << 16) |
         (uint32_t{static_cast<uint8_t>(s[at + 2])} << 8) | static_cast<uint8_t>(s[at + 3]);
}

TEST(Plot, TwoRunsToAPngOfTheExpectedSize) {
  const std::string root = FreshDir("plot-ok");
  fs::create_directories(root + "/es");
  fs::create_directories(root + "/a3c");
  WriteMetrics(root + "/es");
  WriteMetrics(root + "/a3c");
  const std::string png = root + "/curves.png";
  const std::string log = root + "/log";
  ASSERT_EQ(RunStrider({"plot", root + "/es", root + "/a3c", "--out", png}, log), 0)
      << ReadFile(log);
  const std::string bytes = ReadFile(png);
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian(bytes, 16), 1200u);  // two panels side by side
  EXPECT_EQ(BigEndian(bytes, 20), 450u);

  const std::string one = root + "/steps.png";
  ASSERT_EQ(RunStrider({"plot", root + "/es", "--out", one, "--x", "steps"}, log), 0)
      << ReadFile(log);
  const std::string b1 = ReadFile(one);
  ASSERT_GE(b1.size(), 24u);
  EXPECT_EQ(BigEndian(b1, 16), 800u);
  EXPECT_EQ(BigEndian(b1, 20), 500u);
}

TEST(Plot, MissingOrGarbledMetricsFailWithAMessage) {
  const std::string root = FreshDir("plot-bad");
  fs::create_directories(root + "/empty");
  const std::string log = root + "/log";
  EXPECT_NE(RunStrider({"plot", root + "/empty", "--out", root + "/x.png"}, log), 0);
  EXPECT_NE(ReadFile(log).find("metrics.jsonl"), std::string::npos) << ReadFile(log);
  EXPECT_FALSE(fs::exists(root + "/x.png"));

  fs::create_directories(root + "/garbled");
  std::ofstream(root + "/garbled/metrics.jsonl")
      << "{\"generation\":0,\"mean_return\":1,\"env_steps_total\":10,\"elapsed_seconds\":1}\n"
      << "{\"generation\":1,\"mean_ret\n";
  const std::string log2 = root + "/log2";
  EXPECT_NE(RunStrider({"plot", root + "/garbled", "--out", root + "/y.png"}, log2), 0);
  EXPECT_NE(ReadFile(log2).find("line 2"), std::string::npos) << ReadFile(log2);
  EXPECT_FALSE(fs::exists(root + "/y.png"));
}

}  // namespace
