// What `strider train` prints when its run ends (app/next_steps.h), alone:
// paths relative inside the working directory and quoted when the shell needs
// it; the commands for latest.pb, for best.pb, and none without a checkpoint
// (through the binary: tests/process/next_steps_process_test.cc).
#include "app/next_steps.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace strider {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;

TEST(NextSteps, PathsAreRelativeInsideTheWorkingDirectoryAndQuotedWhenNeeded) {
  using app::ShellPath;
  EXPECT_EQ(ShellPath("/home/u/strider/runs/walker", "/home/u/strider"), "runs/walker");
  EXPECT_EQ(ShellPath("runs/walker/", "/home/u/strider"), "runs/walker");
  EXPECT_EQ(ShellPath("/tmp/runs/x", "/home/u/strider"), "/tmp/runs/x");
  EXPECT_EQ(ShellPath("../other/run", "/home/u/strider"), "/home/u/other/run");
  EXPECT_EQ(ShellPath("/tmp/a b", "/home/u"), "'/tmp/a b'");
  EXPECT_EQ(ShellPath("/tmp/it's", "/home/u"), "'/tmp/it'\\''s'");
  EXPECT_EQ(ShellPath("/tmp/$HOME", "/home/u"), "'/tmp/$HOME'");
}

TEST(NextSteps, LatestWithoutBestNothingWithoutACheckpoint) {
  const fs::path cwd = FreshDir("next-paths");
  const app::NextStepsOptions o{.program = cwd / "strider", .run_dir = "run", .cwd = cwd};
  EXPECT_EQ(app::NextSteps(o), "");  // no run folder
  fs::create_directories(cwd / "run/checkpoints");
  EXPECT_EQ(app::NextSteps(o), "");  // no checkpoint in it
  std::ofstream(cwd / "run/checkpoints/latest.pb") << "x";
  const std::string latest = app::NextSteps(o);
  EXPECT_NE(latest.find("\n  ./strider evaluate run/checkpoints/latest.pb\n"), std::string::npos)
      << latest;
  EXPECT_NE(latest.find("\n  ./strider plot run --out run/curves.png\n"), std::string::npos)
      << latest;
  std::ofstream(cwd / "run/checkpoints/best.pb") << "x";
  const std::string best = app::NextSteps(o);
  EXPECT_NE(best.find("\n  ./strider render run/checkpoints/best.pb --every 3 --out "
                      "run/walker.gif\n"),
            std::string::npos)
      << best;
  EXPECT_EQ(best.find("latest.pb"), std::string::npos) << best;
}

}  // namespace
}  // namespace strider
