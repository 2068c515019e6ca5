// The `strider parity` program's exit code: 0 on a golden file of the
// reference's, 1 on a copy with one observation changed by one float32 ulp
// (the checker alone: tests/parity/parity_test.cc).
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/golden.h"

namespace strider::parity {
namespace {

std::string WriteTemp(const std::string& name, const std::vector<std::string>& lines) {
  return testing::WriteTempLines("parity_program_test_" + name, lines);
}
using testing::GoldenLines;

int RunStrider(const std::string& args) {
  const std::string cmd = std::string(STRIDER_BINARY) + " parity " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ParityProgram, ExitsZeroOnAGoldenFileAndNonZeroOnATamperedCopy) {
  const std::string golden = testing::GoldenPath("hardcore_zero.jsonl");
  EXPECT_EQ(RunStrider("--quiet " + golden), 0);

  // One observation entry of one step line changed by one float32 ulp.
  std::vector<std::string> lines = GoldenLines("hardcore_zero.jsonl", 117);
  ASSERT_EQ(lines.size(), 117u);
  auto step = nlohmann::json::parse(lines[10]);
  ASSERT_EQ(step["type"], "step");
  const float v = static_cast<float>(step["obs"][5].get<double>());
  step["obs"][5] = static_cast<double>(std::nextafter(v, 1.0f));
  lines[10] = step.dump();
  const std::string tampered = WriteTemp("tampered.jsonl", lines);
  EXPECT_EQ(RunStrider("--quiet " + tampered), 1);
  // And the untampered first episode alone still passes.
  lines = GoldenLines("hardcore_zero.jsonl", 117);
  EXPECT_EQ(RunStrider(WriteTemp("untampered.jsonl", lines)), 0);
}

}  // namespace
}  // namespace strider::parity
