#include "run/config_file.h"

#include <fstream>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "tests/support/status_matchers.h"

namespace strider::run {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigFile, ReadsKeysOverDefaults) {
  const auto c = LoadConfigFile<config::EsConfig>(
      Write("ok.toml", "population = 64\nsigma = 0.1\nhidden = [16, 8]\nhardcore = true\n"), {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->population, 64);
  EXPECT_EQ(c->sigma, 0.1);
  EXPECT_EQ(c->hidden, (std::vector<int>{16, 8}));
  EXPECT_TRUE(c->hardcore);
  EXPECT_EQ(c->eval_every, config::EsConfig{}.eval_every);
}

// What a --resume holds against the checkpoint (app/run_config.h): the keys
// the file names, defaults included, and nothing the file does not name.
TEST(ConfigFile, ReportsTheKeysTheFileSets) {
  std::set<std::string> keys;
  const auto es = LoadConfigFile<config::EsConfig>(
      Write("keys.toml", "population = 64\nsigma = 0.02\nhardcore = false\n"), {}, &keys);
  ASSERT_TRUE(es.ok()) << es.status().message();
  EXPECT_EQ(keys, (std::set<std::string>{"hardcore", "population", "sigma"}));
  std::set<std::string> a3c_keys;
  const auto a3c =
      ParseConfig<config::A3cConfig>("n_steps = 20\nseed = 3\n", "a3c.toml", {}, &a3c_keys);
  ASSERT_TRUE(a3c.ok()) << a3c.status().message();
  EXPECT_EQ(a3c_keys, (std::set<std::string>{"n_steps", "seed"}));
  EXPECT_EQ(a3c->n_steps, 20);
}

TEST(ConfigFile, UnknownKeyIsAnErrorThatNamesIt) {
  const auto c = LoadConfigFile<config::EsConfig>(Write("typo.toml", "populaton = 64\n"), {});
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("unknown key 'populaton'"), std::string::npos);
}

TEST(ConfigFile, WrongTypeAndInvalidValueAreErrors) {
  EXPECT_FALSE(
      LoadConfigFile<config::EsConfig>(Write("type.toml", "population = \"many\"\n"), {}).ok());
  const auto odd = LoadConfigFile<config::EsConfig>(Write("odd.toml", "population = 7\n"), {});
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.status().message().find("population must be even"), std::string::npos);
}

// Found by fuzz/config_fuzz.cc: 2^32 + 2 used to be narrowed to population 2.
TEST(ConfigFile, IntegerBeyondTheFieldsRangeIsAnErrorNotNarrowed) {
  const auto big =
      LoadConfigFile<config::EsConfig>(Write("big.toml", "population = 4294967298\n"), {});
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("population must be at most 2147483647"), std::string::npos)
      << big.status().message();
  // A float is not an integer, however whole (4e22 once reached an unchecked cast).
  EXPECT_FALSE(LoadConfigFile<config::EsConfig>(Write("float.toml", "seed = 4e22\n"), {}).ok());
  EXPECT_FALSE(
      LoadConfigFile<config::EsConfig>(Write("float2.toml", "population = 64.0\n"), {}).ok());
  EXPECT_FALSE(
      LoadConfigFile<config::EsConfig>(Write("float3.toml", "hidden = [4e22]\n"), {}).ok());
}

TEST(ConfigFile, SyntaxErrorNamesTheLine) {
  const auto c =
      LoadConfigFile<config::EsConfig>(Write("syntax.toml", "sigma = 0.1\npopulation = = 3\n"), {});
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find(":2:"), std::string::npos) << c.status().message();
}

TEST(ConfigFile, WrittenConfigReadsBackEqual) {
  config::EsConfig c;
  c.population = 32;
  c.sigma = 0.123456789;
  c.hidden = {7, 9, 11};
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 19;
  const auto back = LoadConfigFile<config::EsConfig>(Write("round.toml", ConfigToToml(c)), {});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->population, 32);
  EXPECT_EQ(back->sigma, 0.123456789);
  EXPECT_EQ(back->hidden, c.hidden);
  EXPECT_EQ(back->policy, common::PolicyKind::kLstm);
  EXPECT_EQ(back->lstm_size, 19);
}

TEST(ConfigFile, PolicyIsMlpLstmOrMixtureAndAnythingElseListsTheChoices) {
  EXPECT_EQ(config::EsConfig{}.policy, common::PolicyKind::kMlp);
  const auto lstm = LoadConfigFile<config::EsConfig>(
      Write("lstm.toml", "policy = \"lstm\"\nlstm_size = 16\n"), {});
  ASSERT_TRUE(lstm.ok()) << lstm.status().message();
  EXPECT_EQ(lstm->policy, common::PolicyKind::kLstm);
  EXPECT_EQ(lstm->lstm_size, 16);
  for (const char* bad : {"policy = \"gru\"\n", "policy = 1\n", "policy = [\"lstm\"]\n"}) {
    const auto c = LoadConfigFile<config::EsConfig>(Write("bad-policy.toml", bad), {});
    ASSERT_FALSE(c.ok()) << bad;
    EXPECT_NE(c.status().message().find("policy must be \"mlp\", \"lstm\" or \"mixture\""),
              std::string::npos)
        << c.status().message();
  }
  for (const char* bad : {"lstm_size = 0\n", "lstm_size = 1025\n"}) {
    const auto c = LoadConfigFile<config::EsConfig>(Write("bad-size.toml", bad), {});
    ASSERT_FALSE(c.ok()) << bad;
    EXPECT_NE(c.status().message().find("lstm_size must be in [1, 1024]"), std::string::npos)
        << c.status().message();
  }
}

TEST(ConfigFile, CurriculumKeysRead) {
  const auto c =
      LoadConfigFile<config::EsConfig>(Write("curriculum.toml",
                                             "hardcore = true\ncurriculum_start = 0.25\n"
                                             "curriculum_generations = 40\nobstacles = [\"pit\", "
                                             "\"stump\"]\n"),
                                       {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->curriculum_start, 0.25);
  EXPECT_EQ(c->curriculum_generations, 40);
  EXPECT_EQ(c->obstacles, env::kPitBit | env::kStumpBit);
  // The defaults: no curriculum, every obstacle kind.
  const auto d = LoadConfigFile<config::EsConfig>(Write("plain.toml", "hardcore = true\n"), {});
  ASSERT_OK(d);
  EXPECT_EQ(d->curriculum_start, 1.0);
  EXPECT_EQ(d->curriculum_generations, 0);
  EXPECT_EQ(d->obstacles, env::kAllObstacles);
}

TEST(ConfigFile, BadCurriculumIsAnErrorThatNamesTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"hardcore = true\nobstacles = [\"grass\"]\n", "obstacles must be a list"},
      {"hardcore = true\nobstacles = []\n", "obstacles must be a list"},
      {"hardcore = true\nobstacles = \"stump\"\n", "obstacles must be a list"},
      {"hardcore = true\nobstacles = [\"pit\", \"pit\"]\n", "obstacles names \"pit\" twice"},
      {"hardcore = true\ncurriculum_start = 1.5\ncurriculum_generations = 5\n",
       "curriculum_start must be in [0, 1]"},
      {"hardcore = true\ncurriculum_start = 0.5\n", "needs curriculum_generations > 0"},
      {"curriculum_start = 0.5\ncurriculum_generations = 5\n", "hardcore terrain only"},
      {"obstacles = [\"stump\"]\n", "hardcore terrain only"},
  };
  for (const auto& [text, want] : cases) {
    const auto c = LoadConfigFile<config::EsConfig>(Write("bad_curriculum.toml", text), {});
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_NE(c.status().message().find(want), std::string::npos) << c.status().message();
  }
}

TEST(ConfigFile, WrittenCurriculumReadsBackEqual) {
  config::EsConfig c;
  c.hardcore = true;
  c.curriculum_start = 0.123456789;
  c.curriculum_generations = 77;
  c.obstacles = env::kStairsBit | env::kPitBit;
  const auto back =
      LoadConfigFile<config::EsConfig>(Write("round_curriculum.toml", ConfigToToml(c)), {});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->curriculum_start, c.curriculum_start);
  EXPECT_EQ(back->curriculum_generations, 77);
  EXPECT_EQ(back->obstacles, c.obstacles);
}

TEST(A3cConfigFile, CurriculumKeysReadAndWriteBack) {
  const auto c = ParseConfig<config::A3cConfig>(
      "hardcore = true\ncurriculum_start = 0.5\ncurriculum_steps = 3000000\n"
      "obstacles = [\"stairs\"]\n",
      "a3c.toml", {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->curriculum_start, 0.5);
  EXPECT_EQ(c->curriculum_steps, 3000000u);
  EXPECT_EQ(c->obstacles, env::kStairsBit);
  const auto back = ParseConfig<config::A3cConfig>(ConfigToToml(*c), "back.toml", {});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->curriculum_start, 0.5);
  EXPECT_EQ(back->curriculum_steps, 3000000u);
  EXPECT_EQ(back->obstacles, env::kStairsBit);
  const auto bad =
      ParseConfig<config::A3cConfig>("hardcore = true\ncurriculum_start = 0.5\n", "bad.toml", {});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("needs curriculum_steps > 0"), std::string::npos)
      << bad.status().message();
}

}  // namespace
}  // namespace strider::run
