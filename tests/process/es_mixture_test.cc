// A gated mixture policy end to end through the real `strider` binary, over
// real processes and sockets: `strider mix` builds one from two committed
// hardcore checkpoints and writes a checkpoint that evaluate, render and
// inspect read; ES trains it (--init-from) to the same bits with 1 and 3
// workers, and its generation 0 is the mixture as written.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

const std::string kRuns = std::string(STRIDER_SOURCE_DIR) + "/docs/results/runs/";
const std::string kLstmExpert = kRuns + "es_hardcore_lstm_fine/checkpoints/best.pb";
const std::string kMlpExpert = kRuns + "es_hardcore_stumps/checkpoints/gen-000400.pb";

int Strider(const std::vector<std::string>& args, const std::string& log, std::string* out) {
  std::filesystem::remove(log);
  Process p(args, log);
  const int rc = p.Wait(180s);
  *out = testing::ReadFile(log);
  return rc;
}

std::string Figures(const std::string& out) {
  const size_t at = out.find("episodes=");
  return at == std::string::npos ? "none in: " + out : out.substr(at, out.find('\n', at) - at);
}

class EsMixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(FreshDir("mixture"));
    std::string out;
    rc_ = Strider({"mix", "--a", kLstmExpert, "--b", kMlpExpert, "--out", Mix(), "--episodes", "3",
                   "--rounds", "2", "--validation-episodes", "2", "--threads", "2"},
                  *dir_ + "/mix.log", &out);
    out_ = new std::string(out);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete out_;
  }
  static std::string Mix() { return *dir_ + "/mix.pb"; }
  static std::string Train(const std::string& name, int workers, int generations) {
    std::ofstream(*dir_ + "/mixture.toml")
        << "hardcore = true\npolicy = \"mixture\"\nlstm_size = 32\ngate_hidden = 16\n"
           "hidden = [40, 40]\nmax_episode_steps = 200\nseed = 3\npopulation = 8\n"
           "eval_every = 2\neval_episodes = 2\nsigma = 0.02\nstep_size = 0.003\n";
    std::string out;
    EXPECT_EQ(Strider({"train", "--workers", std::to_string(workers), "--quiet", "--out",
                       *dir_ + "/" + name, "--config", *dir_ + "/mixture.toml", "--init-from",
                       Mix(), "--generations", std::to_string(generations)},
                      *dir_ + "/" + name + ".log", &out),
              0)
        << out;
    return *dir_ + "/" + name;
  }
  static std::string* dir_;
  static std::string* out_;
  static int rc_;
};
std::string* EsMixture::dir_ = nullptr;
std::string* EsMixture::out_ = nullptr;
int EsMixture::rc_ = -1;

TEST_F(EsMixture, MixFitsTheGateInRoundsAndWritesACheckpoint) {
  ASSERT_EQ(rc_, 0) << *out_;
  EXPECT_NE(out_->find("into mixture of lstm 32, gate 16, history 1, hidden [40, 40], 23225 "
                       "parameters"),
            std::string::npos)
      << *out_;
  EXPECT_NE(out_->find("round 0 | oracle acting"), std::string::npos) << *out_;
  EXPECT_NE(out_->find("round 1 | gate acting"), std::string::npos) << *out_;
  EXPECT_NE(out_->find("wrote " + Mix()), std::string::npos) << *out_;
  EXPECT_TRUE(std::filesystem::exists(Mix()));
}

TEST_F(EsMixture, EvaluateRenderAndInspectReadIt) {
  ASSERT_EQ(rc_, 0) << *out_;
  std::string one, two, out;
  ASSERT_EQ(
      Strider({"evaluate", Mix(), "--episodes", "2", "--threads", "1"}, *dir_ + "/e1.log", &one), 0)
      << one;
  EXPECT_NE(one.find("policy mixture of lstm 32, gate 16"), std::string::npos) << one;
  ASSERT_EQ(
      Strider({"evaluate", Mix(), "--episodes", "2", "--threads", "2"}, *dir_ + "/e2.log", &two), 0)
      << two;
  EXPECT_EQ(Figures(one), Figures(two));
  ASSERT_EQ(Strider({"render", Mix(), "--out", *dir_ + "/mix.gif", "--max-steps", "40", "--every",
                     "20", "--scale", "0.2"},
                    *dir_ + "/render.log", &out),
            0)
      << out;
  EXPECT_GT(std::filesystem::file_size(*dir_ + "/mix.gif"), 100u);
  ASSERT_EQ(Strider({"inspect", Mix()}, *dir_ + "/inspect.log", &out), 0) << out;
  EXPECT_NE(out.find("\nparams 23225 "), std::string::npos) << out;
}

TEST_F(EsMixture, TrainingItGivesTheSameBitsWithOneAndThreeWorkers) {
  ASSERT_EQ(rc_, 0) << *out_;
  // Generation 0 alone: the run starts from the mixture as written.
  EXPECT_EQ(EsParams(Train("start", 1, 0)), EsParams(Mix()));
  uint64_t g = 0;
  const std::string one = EsParams(Train("one", 1, 3), &g);
  EXPECT_EQ(g, 3u);
  EXPECT_NE(one, EsParams(Mix())) << "ES moved the parameters";
  EXPECT_EQ(EsParams(Train("three", 3, 3)), one);
}

}  // namespace
}  // namespace strider
