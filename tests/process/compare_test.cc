// strider compare with each algorithm's own config, run as a user would: a
// short hardcore comparison of a warm-started ES and A3C writes its table
// (naming the task, the command that reproduces it and both runs' rows) and
// both runs' folders on hardcore; configs that disagree on the terrain are
// refused before anything runs.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace {

namespace fs = std::filesystem;
using strider::testing::Count;
using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

const std::string kPolicies = std::string(STRIDER_SOURCE_DIR) + "/policies/";

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(Compare, EachAlgorithmsHardcoreConfigAndWarmStart) {
  const std::string root = FreshDir("compare-hardcore");
  Write(root + "/es.toml",
        "hardcore = true\npopulation = 8\neval_every = 1\neval_episodes = 2\n"
        "max_episode_steps = 200\n");
  Write(root + "/a3c.toml",
        "hardcore = true\nenvs_per_learner = 2\neval_every_steps = 2000\neval_episodes = 2\n");
  const std::string log = root + "/log";
  Process p({"compare", "--seconds", "4", "--workers", "1", "--final-episodes", "2", "--es-config",
             root + "/es.toml", "--a3c-config", root + "/a3c.toml", "--es-init-from",
             kPolicies + "es_bipedal_walker.pb", "--a3c-init-from",
             kPolicies + "a3c_bipedal_walker.pb", "--out", root + "/out"},
            log);
  ASSERT_TRUE(p.started());
  ASSERT_EQ(p.Wait(std::chrono::seconds(120)), 0) << ReadFile(log);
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
