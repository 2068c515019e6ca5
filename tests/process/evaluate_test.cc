// `strider evaluate` as a user runs it: the test seed range by default and
// which range --seeds falls in; how episodes end (finished, timed out,
// fallen) and, on hardcore courses built with only one obstacle kind, that
// the table puts the committed walker's falls at that kind; --jsonl rows. And
// the outcomes under it (RunPolicyOutcomes) for a short time limit.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/fall_table.h"
#include "common/es_seeds.h"
#include "tests/support/process.h"
#include "worker/checkpoint_policy.h"

namespace strider {
namespace {

const std::string kWalker = std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb";

testing::CommandOutput Evaluate(const std::string& args) {
  return testing::RunStriderCommand("evaluate " + args);
}

std::vector<nlohmann::json> Rows(const std::string& jsonl) {
  std::vector<nlohmann::json> rows;
  std::istringstream in(jsonl);
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// The falls column of the table row for `obstacle` ("  stump  3  60.0%  1").
int FallsInTable(const std::string& text, const std::string& obstacle) {
  const size_t at = text.find("\n  " + obstacle + " ");
  if (at == std::string::npos) return -1;
  return std::stoi(text.substr(at + 3 + obstacle.size()));
}

TEST(Evaluate, DefaultSeedsAreTheTestRange) {
  const testing::CommandOutput r = Evaluate(kWalker + " --episodes 3 --threads 2 --jsonl");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the test range [2^31, 2^32)"), std::string::npos) << r.err;
  const auto rows = Rows(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  for (uint64_t j = 0; j < 3; ++j) {
    EXPECT_EQ(rows[j]["seed"].get<uint64_t>(), (uint64_t{1} << 31) + j);
    EXPECT_EQ(rows[j]["seed"].get<uint64_t>(), common::TestEnvSeed(j));
  }
}

TEST(Evaluate, SeedRangesAreNamedAndTheDishonestOnesWarned) {
  struct Case {
    const char* seeds;
    const char* names;
    bool warns;
  };
  const Case cases[] = {
      {"5:7", "in the training [0, 2^30) range", true},
      {"1073741824:1073741826", "in the validation [2^30, 2^31) range", true},
      {"2147483647:2147483649", "in the validation [2^30, 2^31) and test [2^31, 2^32) ranges",
       true},
      {"2147483648:2147483650", "in the test [2^31, 2^32) range", false},
      {"4294967296", "in the unassigned [2^32, 2^64) range", false},
  };
  for (const Case& c : cases) {
    const testing::CommandOutput r = Evaluate(kWalker + " --threads 2 --seeds " + c.seeds);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(c.names), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("not an honest test score") != std::string::npos, c.warns) << r.out;
  }
}

TEST(Evaluate, CommittedWalkerFinishesNormalTerrain) {
  const testing::CommandOutput r = Evaluate(kWalker + " --episodes 3 --threads 2 --jsonl");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ends: finished 3 (100.0%), timed out 0 (0.0%), fallen 0 (0.0%); course "
                       "covered 100.0%"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("falls by the obstacle"), std::string::npos) << "hardcore only";
  for (const auto& row : Rows(r.out)) {
    EXPECT_EQ(row["end"], "finished");
    EXPECT_TRUE(row["obstacle"].is_null());
    EXPECT_EQ(row["course_share"].get<double>(), 1.0);
    EXPECT_GT(row["final_hull_x"].get<double>(), 88.66);
  }
}

// The committed walker learned on normal terrain: on a hardcore course with
// one obstacle kind it falls there (or, blocked by a stump, falls back onto
// the grass before it).
TEST(Evaluate, TableAttributesFallsToTheCoursesOnlyObstacleKind) {
  const char* kinds[] = {"stump", "stairs", "pit"};
  for (const std::string kind : kinds) {
    SCOPED_TRACE(kind);
    const testing::CommandOutput r =
        Evaluate(kWalker + " --hardcore --obstacles " + kind + " --episodes 8 --threads 2 --jsonl");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("a modified course, not a BipedalWalkerHardcore-v3 score"),
              std::string::npos);
    int fallen = 0, at_kind = 0, on_grass = 0;
    for (const auto& row : Rows(r.out)) {
      if (row["end"] != "fallen") continue;
      ++fallen;
      at_kind += row["obstacle"] == kind;
      on_grass += row["obstacle"] == "grass";
    }
    EXPECT_GE(fallen, 6) << r.err;
    EXPECT_GE(4 * at_kind, 3 * fallen) << r.err;
    EXPECT_EQ(at_kind + on_grass, fallen);
    EXPECT_EQ(FallsInTable(r.err, kind), at_kind) << r.err;
    EXPECT_EQ(FallsInTable(r.err, "grass"), on_grass) << r.err;
    for (const std::string other : kinds) {
      if (other != kind) {
        EXPECT_EQ(FallsInTable(r.err, other), 0) << r.err;
      }
    }
  }
}

TEST(Evaluate, TrueHardcoreTaskPrintsTheTableOfEveryKind) {
  const testing::CommandOutput r = Evaluate(kWalker + " --hardcore --episodes 4 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("BipedalWalkerHardcore-v3"), std::string::npos);
  EXPECT_EQ(r.out.find("modified course"), std::string::npos) << r.out;
  int falls = 0;
  for (const char* k : {"stump", "stairs", "pit", "grass"}) {
    const int n = FallsInTable(r.out, k);
    ASSERT_GE(n, 0) << k << "\n" << r.out;
    falls += n;
  }
  const size_t at = r.out.find("fallen ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(falls, std::stoi(r.out.substr(at + 7))) << r.out;
}

TEST(Evaluate, BadTerrainOptionsAreClearErrors) {
  const std::pair<std::string, std::string> cases[] = {
      {"--hardcore --obstacles grass", "write stump, stairs, pit"},
      {"--hardcore --difficulty 2", "difficulty must be in [0, 1]"},
      {"--obstacles pit", "add --hardcore"},
      {"--seeds 0:2000000", "more than 1000000 seeds"},
  };
  for (const auto& [args, want] : cases) {
    const testing::CommandOutput r = Evaluate(kWalker + " " + args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << ": " << r.err;
  }
}

TEST(EvaluateOutcomes, ShortTimeLimitTimesOutAndTheTallySaysSo) {
  auto policy = worker::LoadCheckpointPolicy(kWalker);
  ASSERT_TRUE(policy.ok()) << policy.status().message();
  policy->config.max_episode_steps = 40;
  const std::vector<uint64_t> seeds = {common::TestEnvSeed(0), common::TestEnvSeed(1)};
  const auto outcomes = worker::RunPolicyOutcomes(*policy, seeds, 2, {});
  ASSERT_EQ(outcomes.size(), 2u);
  for (const auto& o : outcomes) {
    EXPECT_EQ(o.end, env::EpisodeEnd::kTimedOut);
    EXPECT_EQ(o.steps, 40);
    EXPECT_EQ(o.obstacle, env::CourseFeature::kGrass);
    EXPECT_GT(o.final_hull_x, env::kInitX);
  }
  const app::EndTally t = app::TallyEnds(outcomes);
  EXPECT_EQ(t.timed_out, 2);
  EXPECT_EQ(t.timeouts_at[static_cast<size_t>(env::CourseFeature::kGrass)], 2);
  EXPECT_NEAR(t.course_share, outcomes[0].final_hull_x / env::kCourseLength, 0.01);
  EXPECT_NE(app::FormatEndTally(t, false).find("timed out 2 (100.0%)"), std::string::npos);
}

}  // namespace
}  // namespace strider
