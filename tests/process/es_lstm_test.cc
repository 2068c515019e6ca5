// ES with policy = "lstm" through the real `strider` binary, over real
// processes and sockets: the final parameters are bit-identical with 1 and 3
// workers and across a stop and --resume; evaluate, render and inspect read
// the LSTM checkpoint; and an MLP checkpoint warm-started into an LSTM run
// evaluates exactly as the MLP.
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/reference_run.h"
#include "tests/support/stopped_run.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

const std::string kCommitted = std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb";

// A small LSTM run: 8 generations of 16 episodes of at most 400 steps.
const std::vector<std::string> kRun = EsFlags({.seed = 7,
                                               .generations = 8,
                                               .population = 16,
                                               .eval_every = 4,
                                               .eval_episodes = 2,
                                               .more = {"--lstm-size", "8", "--policy", "lstm"}});

std::vector<std::string> TrainArgs(const std::string& dir, int workers) {
  std::ofstream(dir + "/lstm.toml") << "max_episode_steps = 400\nhidden = [16]\n";
  return With({"train", "--workers", std::to_string(workers), "--quiet", "--out", dir + "/run",
               "--config", dir + "/lstm.toml"},
              kRun);
}

// `strider ARGS` to its end; its exit code, its output in *out.
int Strider(const std::vector<std::string>& args, const std::string& log, std::string* out) {
  std::filesystem::remove(log);
  Process p(args, log);
  const int rc = p.Wait(120s);
  *out = testing::ReadFile(log);
  return rc;
}

std::string Train(const std::string& name, int workers) {
  const std::string dir = FreshDir(name);
  std::string out;
  EXPECT_EQ(Strider(TrainArgs(dir, workers), dir + "/log", &out), 0) << out;
  return dir + "/run";
}

// The line of `evaluate`'s output that holds the figures.
std::string Figures(const std::string& out) {
  const size_t at = out.find("episodes=");
  return at == std::string::npos ? "none in: " + out : out.substr(at, out.find('\n', at) - at);
}

// Reference(): the folder of the run with one worker.
using EsLstm = ReferenceRunTest<[] { return Train("lstm-reference", 1); }>;

TEST_F(EsLstm, SameParametersWithOneAndThreeWorkers) {
  uint64_t g = 0;
  const std::string ref = EsParams(Reference(), &g);
  EXPECT_EQ(g, 8u);
  EXPECT_EQ(ref.size(), 4u * 1652);  // 4*8*(24+8) + 4*8 cell, 32 -> 16 -> 4 head
  EXPECT_EQ(EsParams(Train("lstm-three", 3)), ref);
}

TEST_F(EsLstm, SameParametersAfterAStopAndResume) {
  const std::string dir = FreshDir("lstm-resume");
  auto train = std::make_unique<Process>(TrainArgs(dir, 1), dir + "/log");
  ASSERT_NO_FATAL_FAILURE(StopAfterTwoGenerations(*train, dir + "/run", dir + "/log", 8));
  std::string out;
  ASSERT_EQ(Strider({"train", "--workers", "1", "--quiet", "--out", dir + "/run", "--resume"},
                    dir + "/resume.log", &out),
            0)
      << out;
  uint64_t g = 0;
  EXPECT_EQ(EsParams(dir + "/run", &g), EsParams(Reference()));
  EXPECT_EQ(g, 8u);
}

TEST_F(EsLstm, EvaluateRenderAndInspectReadTheLstmCheckpoint) {
  const std::string dir = FreshDir("lstm-tools");
  std::string one, two, out;
  ASSERT_EQ(Strider({"evaluate", Reference(), "--episodes", "3", "--threads", "1"},
                    dir + "/eval1.log", &one),
            0)
      << one;
  EXPECT_NE(one.find("policy lstm 8, history 1, hidden [16]"), std::string::npos) << one;
  ASSERT_EQ(Strider({"evaluate", Reference(), "--episodes", "3", "--threads", "3"},
                    dir + "/eval3.log", &two),
            0)
      << two;
  EXPECT_EQ(Figures(one), Figures(two));  // whatever the threads
  ASSERT_EQ(Strider({"render", Reference(), "--out", dir + "/lstm.gif", "--max-steps", "60",
                     "--every", "20", "--scale", "0.2"},
                    dir + "/render.log", &out),
            0)
      << out;
  EXPECT_NE(out.find("steps="), std::string::npos) << out;
  EXPECT_GT(std::filesystem::file_size(dir + "/lstm.gif"), 100u);
  ASSERT_EQ(Strider({"inspect", Reference()}, dir + "/inspect.log", &out), 0) << out;
  EXPECT_NE(out.find("\npolicy lstm 8, history 1, hidden [16]\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nparams 1652 "), std::string::npos) << out;
}

TEST(EsLstmWarmStart, MlpCheckpointInAnLstmRunEvaluatesExactlyAsTheMlp) {
  const std::string dir = FreshDir("lstm-warm");
  std::string out, mlp, lstm;
  // Generation 0 only: the checkpoint holds the warm-started parameters.
  ASSERT_EQ(Strider({"train", "--workers", "1", "--quiet", "--out", dir + "/run", "--policy",
                     "lstm", "--generations", "0", "--init-from", kCommitted},
                    dir + "/train.log", &out),
            0)
      << out;
  ASSERT_EQ(Strider({"evaluate", dir + "/run", "--seeds", "0:2", "--threads", "2"},
                    dir + "/lstm.log", &lstm),
            0)
      << lstm;
  EXPECT_NE(lstm.find("policy lstm 32"), std::string::npos) << lstm;
  ASSERT_EQ(
      Strider({"evaluate", kCommitted, "--seeds", "0:2", "--threads", "2"}, dir + "/mlp.log", &mlp),
      0)
      << mlp;
  EXPECT_EQ(Figures(lstm), Figures(mlp));
  EXPECT_NE(Figures(mlp).find("mean=3"), std::string::npos) << mlp;  // it walks: above 300

  // Another history does not fit: refused, naming both networks.
  EXPECT_NE(Strider({"train", "--workers", "1", "--quiet", "--out", dir + "/bad", "--policy",
                     "lstm", "--history", "2", "--generations", "0", "--init-from", kCommitted},
                    dir + "/bad.log", &out),
            0);
  EXPECT_NE(out.find("does not fit this run's (lstm 32, history 2"), std::string::npos) << out;
}

// --policy and --lstm-size are model flags of both algorithms (A3C's run
// tested in a3c_cluster_test); the ES-only flags stay refused with --algo a3c.
TEST(EsLstmFlags, PolicyFlagsAreCheckedForBothAlgorithms) {
  const std::string dir = FreshDir("lstm-flags");
  std::string out;
  EXPECT_NE(Strider({"train", "--out", dir + "/a", "--policy", "gru"}, dir + "/a.log", &out), 0);
  EXPECT_NE(out.find("gru"), std::string::npos) << out;
  EXPECT_NE(Strider({"train", "--out", dir + "/b", "--policy", "lstm", "--lstm-size", "0"},
                    dir + "/b.log", &out),
            0);
  EXPECT_NE(out.find("lstm_size must be in [1, 1024]"), std::string::npos) << out;
  EXPECT_NE(Strider({"train", "--algo", "a3c", "--out", dir + "/c", "--policy", "lstm",
                     "--lstm-size", "2000"},
                    dir + "/c.log", &out),
            0);
  EXPECT_NE(out.find("lstm_size must be in [1, 1024]"), std::string::npos) << out;
  EXPECT_NE(Strider({"train", "--algo", "a3c", "--out", dir + "/d", "--sigma", "0.1"},
                    dir + "/d.log", &out),
            0);
  EXPECT_NE(out.find("--sigma is an ES flag"), std::string::npos) << out;
}

}  // namespace
}  // namespace strider
