// What `strider train` prints when its run ends (app/next_steps.h): through the
// binary, a short ES run ends with commands that are run here as printed (by
// /bin/sh, from a folder whose name needs quoting) and work on that run; a
// stopped A3C run adds its resume command (the paths' rules alone:
// tests/app/next_steps_test.cc).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace strider {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// The commands after the "what next:" line of `log` (comment lines left out).
std::vector<std::string> PrintedCommands(const std::string& log) {
  std::vector<std::string> commands;
  const size_t at = log.find("; what next:\n");
  if (at == std::string::npos) return commands;
  std::istringstream in(log.substr(at + 13));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  # ", 0) == 0) continue;
    if (line.rfind("  ", 0) != 0) break;
    commands.push_back(line.substr(2));
  }
  return commands;
}

// The one command in `commands` that holds `word`.
std::string CommandWith(const std::vector<std::string>& commands, const std::string& word) {
  std::string found;
  for (const std::string& c : commands) {
    if (c.find(word) != std::string::npos) {
      EXPECT_TRUE(found.empty()) << "two commands hold " << word;
      found = c;
    }
  }
  EXPECT_FALSE(found.empty()) << "no command holds " << word;
  return found;
}

// Runs `command` through /bin/sh as a user pasting it would; its exit code.
int Shell(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " >>'" + log + "' 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(NextSteps, AnEsRunEndsWithCommandsThatWorkOnIt) {
  const std::string base = FreshDir("next-es"), dir = base + "/my run's folder";
  fs::create_directories(dir);
  Process p({"train", "--workers", "1", "--quiet", "--out", dir, "--seed", "3", "--generations",
             "3", "--population", "8", "--eval-every", "2", "--eval-episodes", "1"},
            base + "/train.log");
  ASSERT_EQ(p.Wait(120s), 0) << ReadFile(base + "/train.log");
  const std::string log = ReadFile(base + "/train.log");
  // The path holds a space and a quote: printed as '...run'\''s folder'.
  const std::string shell_dir = "'" + base + "/my run'\\''s folder'";
  EXPECT_NE(log.find("the run in " + shell_dir + " finished; what next:\n"), std::string::npos)
      << log;
  const auto commands = PrintedCommands(log);
  ASSERT_EQ(commands.size(), 4u) << log;
  EXPECT_EQ(log.find("--resume"), std::string::npos) << "a finished run has nothing to resume";
  for (const std::string& c : commands) {
    EXPECT_NE(c.find(shell_dir.substr(0, shell_dir.size() - 1)), std::string::npos) << c;
  }

  // Run as printed (shortened by flags added at the end), by the shell.
  const std::string out = base + "/next.log";
  const std::string evaluate = CommandWith(commands, " evaluate ");
  EXPECT_EQ(evaluate.rfind(std::string(STRIDER_BINARY) + " evaluate ", 0), 0u) << evaluate;
  EXPECT_NE(evaluate.find("/checkpoints/best.pb"), std::string::npos) << evaluate;
  ASSERT_EQ(Shell(evaluate + " --episodes 2 --threads 1", out), 0) << ReadFile(out);
  EXPECT_NE(ReadFile(out).find("episodes=2 mean="), std::string::npos) << ReadFile(out);
  ASSERT_EQ(Shell(CommandWith(commands, " render ") + " --max-steps 20", out), 0) << ReadFile(out);
  EXPECT_GT(fs::file_size(dir + "/walker.gif"), 0u);
  ASSERT_EQ(Shell(CommandWith(commands, " plot "), out), 0) << ReadFile(out);
  EXPECT_GT(fs::file_size(dir + "/curves.png"), 0u);
  EXPECT_EQ(CommandWith(commands, "tensorboard"), "tensorboard --logdir " + shell_dir);
  bool events = false;
  for (const auto& e : fs::directory_iterator(dir)) {
    events = events || e.path().filename().string().rfind("events.out.tfevents.", 0) == 0;
  }
  EXPECT_TRUE(events) << "no TensorBoard events in " << dir;
}

TEST(NextSteps, AStoppedA3cRunSaysHowToResumeIt) {
  const std::string dir = FreshDir("next-a3c");
  Process p({"train", "--algo", "a3c", "--workers", "1", "--quiet", "--out", dir, "--seed", "5",
             "--total-steps", "100000000", "--envs-per-learner", "2", "--eval-every-steps", "5000",
             "--eval-episodes", "1"},
            dir + "/train.log");
  ASSERT_FALSE(testing::WaitForFile(dir + "/checkpoints/best.pb", 120s).empty())
      << ReadFile(dir + "/train.log");
  p.Signal(SIGINT);
  ASSERT_EQ(p.Wait(60s), 0) << ReadFile(dir + "/train.log");
  const std::string log = ReadFile(dir + "/train.log");
  EXPECT_NE(log.find("the run in " + dir + " stopped; what next:\n"), std::string::npos) << log;
  const auto commands = PrintedCommands(log);
  ASSERT_EQ(commands.size(), 5u) << log;
  EXPECT_EQ(commands[0],
            std::string(STRIDER_BINARY) + " train --algo a3c --out " + dir + " --resume");
  const std::string out = dir + "/next.log";
  ASSERT_EQ(Shell(CommandWith(commands, " evaluate ") + " --episodes 1 --threads 1", out), 0)
      << ReadFile(out);
  EXPECT_NE(ReadFile(out).find("A3C"), std::string::npos) << ReadFile(out);
}

}  // namespace
}  // namespace strider
