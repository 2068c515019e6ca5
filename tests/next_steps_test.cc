// What `strider train` prints when its run ends (app/next_steps.h): through the
// binary, a short ES run ends with commands that are run here as printed (by
// /bin/sh, from a folder whose name needs quoting) and work on that run; a
// stopped A3C run adds its resume command. Then the paths' rules alone.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/next_steps.h"
#include "tests/process.h"

namespace strider {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace testing;  // tests/process.h and the other tests/ helpers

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
