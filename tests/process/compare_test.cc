// strider compare with each algorithm's own config, run as a user would: a
// short hardcore comparison of a warm-started ES and A3C writes its table
// (naming the task, the command that reproduces it and both runs' rows) and
// both runs' folders on hardcore; configs that disagree on the terrain are
// refused before anything runs; a comparison stopped by SIGINT runs nothing
// after the stopped run and continues with --resume for the rest of its
// budget (only the same command's).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run/run_files.h"
#include "tests/support/process.h"

namespace {

namespace fs = std::filesystem;
using strider::testing::Count;
using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

const std::string kPolicies = std::string(STRIDER_SOURCE_DIR) + "/policies/";

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A 4-second comparison in `root` with these configs, each warm-started from
// its committed normal walker, on one worker; fails the test if it does not
// finish. Its log is root/log, its table root/out/comparison.md.
void CompareWarmStarted(const std::string& root, const std::string& es_toml,
                        const std::string& a3c_toml) {
  Write(root + "/es.toml", es_toml);
  Write(root + "/a3c.toml", a3c_toml);
  const std::string log = root + "/log";
  Process p({"compare", "--seconds", "4", "--workers", "1", "--final-episodes", "2", "--es-config",
             root + "/es.toml", "--a3c-config", root + "/a3c.toml", "--es-init-from",
             kPolicies + "es_bipedal_walker.pb", "--a3c-init-from",
             kPolicies + "a3c_bipedal_walker.pb", "--out", root + "/out"},
            log);
  ASSERT_TRUE(p.started());
  ASSERT_EQ(p.Wait(std::chrono::seconds(120)), 0) << ReadFile(log);
}

TEST(Compare, EachAlgorithmsHardcoreConfigAndWarmStart) {
  const std::string root = FreshDir("compare-hardcore");
  ASSERT_NO_FATAL_FAILURE(CompareWarmStarted(
      root,
      "hardcore = true\npopulation = 8\neval_every = 1\neval_episodes = 2\n"
      "max_episode_steps = 200\n",
      "hardcore = true\nenvs_per_learner = 2\neval_every_steps = 2000\neval_episodes = 2\n"));
  const std::string log = root + "/log";
  const std::string md = ReadFile(root + "/out/comparison.md");
  EXPECT_NE(md.find("on BipedalWalkerHardcore-v3"), std::string::npos) << md;
  EXPECT_NE(md.find("--es-config " + root + "/es.toml"), std::string::npos) << md;
  EXPECT_NE(md.find("--a3c-init-from " + kPolicies + "a3c_bipedal_walker.pb"), std::string::npos)
      << md;
  EXPECT_NE(md.find("validation seeds, 2 / 2 episodes"), std::string::npos) << md;
  // Both runs trained on hardcore, from the warm starts.
  for (const char* run : {"es", "a3c"}) {
    EXPECT_NE(ReadFile(root + "/out/" + run + "/config.toml").find("hardcore = true"),
              std::string::npos)
        << run;
  }
  EXPECT_EQ(Count(ReadFile(log), "warm start from"), 2u) << ReadFile(log);
}

// Warm-started from the trained normal walkers, both runs are past 300 at
// their first evaluation: the "time to" rows say so, rather than the time
// that evaluation happened to be stamped with (ES's, at the end of
// generation 0).
TEST(Compare, AWarmStartAlreadyPastAMarkIsReportedAsSuch) {
  const std::string root = FreshDir("compare-warm");
  ASSERT_NO_FATAL_FAILURE(
      CompareWarmStarted(root, "population = 8\neval_every = 1\neval_episodes = 2\n",
                         "envs_per_learner = 2\neval_every_steps = 2000\neval_episodes = 2\n"));
  const std::string md = ReadFile(root + "/out/comparison.md");
  for (int mark : {100, 200, 300}) {
    const std::string row = "| time to evaluation return " + std::to_string(mark) +
                            " | at the start (warm start) | at the start (warm start) |";
    EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md;
  }
}

// Stopped 2 s into ES's 6: ES checkpoints, A3C never starts, the log says
// how to continue. A --resume of another command is refused; the same
// command's resumes the same ES run for the rest of its budget, then runs
// A3C and writes the table.
TEST(Compare, AStoppedComparisonContinuesWithResume) {
  const std::string root = FreshDir("compare-resume");
  Write(root + "/es.toml", "population = 8\neval_every = 1\neval_episodes = 1\n");
  Write(root + "/a3c.toml", "envs_per_learner = 2\neval_every_steps = 2000\neval_episodes = 1\n");
  const std::string out = root + "/out";
  const auto command = [&](const std::string& seconds, const std::vector<std::string>& more) {
    std::vector<std::string> c = {"compare",
                                  "--seconds",
                                  seconds,
                                  "--workers",
                                  "1",
                                  "--final-episodes",
                                  "1",
                                  "--es-config",
                                  root + "/es.toml",
                                  "--a3c-config",
                                  root + "/a3c.toml",
                                  "--out",
                                  out};
    c.insert(c.end(), more.begin(), more.end());
    return c;
  };
  const std::string log = root + "/log";
  Process first(command("6", {}), log);
  ASSERT_TRUE(first.started());
  ASSERT_GE(strider::testing::WaitFor(out + "/es/metrics.jsonl", "\n", 2, std::chrono::seconds(30)),
            0)
      << ReadFile(log);
  first.Signal(SIGINT);
  ASSERT_EQ(first.Wait(std::chrono::seconds(60)), 0) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("ES was stopped"), std::string::npos) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("--out " + out + " --resume"), std::string::npos) << ReadFile(log);
  EXPECT_FALSE(fs::exists(out + "/a3c"));
  EXPECT_FALSE(fs::exists(out + "/comparison.md"));
  auto stopped = strider::run::LoadCheckpoint(out + "/es");
  ASSERT_TRUE(stopped.ok()) << stopped.status().message();
  ASSERT_LT(stopped->elapsed_seconds(), 5.0);

  const std::string other = root + "/other.log";
  Process mismatch(command("7", {"--resume"}), other);
  EXPECT_EQ(mismatch.Wait(std::chrono::seconds(30)), 2) << ReadFile(other);
  EXPECT_NE(ReadFile(other).find("holds the comparison `strider compare --seconds 6"),
            std::string::npos)
      << ReadFile(other);

  const std::string again = root + "/again.log";
  Process resumed(command("6", {"--resume"}), again);
  ASSERT_EQ(resumed.Wait(std::chrono::seconds(120)), 0) << ReadFile(again);
  EXPECT_NE(ReadFile(again).find("ES resumes at"), std::string::npos) << ReadFile(again);
  auto es = strider::run::LoadCheckpoint(out + "/es");
  ASSERT_TRUE(es.ok()) << es.status().message();
  EXPECT_EQ(es->run_id(), stopped->run_id());
  EXPECT_GT(es->generation(), stopped->generation());
  EXPECT_GE(es->elapsed_seconds(), 5.0);  // the budget's rest, not a new 6 s
  EXPECT_LT(es->elapsed_seconds(), 9.0);
  EXPECT_TRUE(fs::exists(out + "/a3c/budget-spent"));
  EXPECT_NE(ReadFile(out + "/comparison.md").find("| wall-clock time | 6 s |"), std::string::npos)
      << ReadFile(out + "/comparison.md");
}

TEST(Compare, ConfigsOnDifferentTerrainsAreRefused) {
  const std::string root = FreshDir("compare-mismatch");
  Write(root + "/es.toml", "hardcore = true\n");
  Write(root + "/a3c.toml", "hardcore = false\n");
  const std::string log = root + "/log";
  Process p({"compare", "--seconds", "1", "--es-config", root + "/es.toml", "--a3c-config",
             root + "/a3c.toml", "--out", root + "/out"},
            log);
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.Wait(std::chrono::seconds(30)), 2);
  EXPECT_NE(ReadFile(log).find("set `hardcore` the same in both"), std::string::npos)
      << ReadFile(log);
  EXPECT_FALSE(fs::exists(root + "/out/es"));
}

}  // namespace
