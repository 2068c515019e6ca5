// The program exits by the kind of its error, whichever subcommand meets it:
// a file that is not there 2, a damaged one 1, a failed write 3 (the kinds
// and codes alone: tests/app/status_kinds_test.cc).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "app/exit_codes.h"
#include "tests/support/process.h"
#include "tests/support/test_folder.h"

namespace strider {
namespace {

namespace fs = std::filesystem;

using StatusKinds = testing::FolderTest;

// The same kind gives the same code whichever subcommand meets it.
TEST_F(StatusKinds, TheProgramExitsByTheKind) {
  const std::string missing = (dir_ / "nowhere.pb").string();
  const std::string damaged = Write("damaged.pb", std::string(64, '\x17'));
  const std::string log = (dir_ / "log").string();
  std::string out;
  for (const char* command : {"evaluate", "inspect"}) {
    EXPECT_EQ(testing::RunStrider({command, missing}, log, &out), app::kExitBadInput) << out;
    EXPECT_NE(out.find("nowhere.pb"), std::string::npos) << out;
    EXPECT_EQ(testing::RunStrider({command, damaged}, log, &out), app::kExitFailed) << out;
    EXPECT_NE(out.find("damaged.pb"), std::string::npos) << out;
  }
  EXPECT_EQ(testing::RunStrider({"render", damaged, "--out", (dir_ / "a.gif").string()}, log, &out),
            app::kExitFailed)
      << out;
  // A GIF into a folder that cannot be made: the write fails.
  const std::string file = Write("plain", "x");
  EXPECT_EQ(testing::RunStrider(
                {"render", "--policy", "zero", "--max-steps", "3", "--out", file + "/sub/a.gif"},
                log, &out),
            app::kExitIoFailed)
      << out;
}

}  // namespace
}  // namespace strider
