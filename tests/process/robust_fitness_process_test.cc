// Robust fitness (episodes_per_candidate = k) through the real `strider`
// binary over real processes and sockets: bit-identical parameters with one
// and three workers and across a stop and --resume, other bits than k = 1
// (its seeds, units, ranks and episodes alone:
// tests/coordinator/robust_fitness_test.cc).
#include <csignal>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run/run_files.h"
#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/reference_run.h"
#include "tests/support/status_matchers.h"
#include "tests/support/stopped_run.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// A small run of 3 terrains per candidate: 6 generations of 12 candidates,
// episodes of at most 200 steps.
const std::vector<std::string> kRun =
    EsFlags({.seed = 11, .generations = 6, .population = 12, .eval_every = 5, .eval_episodes = 2});

std::vector<std::string> TrainArgs(const std::string& dir, int workers, int k) {
  std::ofstream(dir + "/k.toml") << "max_episode_steps = 200\nepisodes_per_candidate = " << k
                                 << "\n";
  return With({"train", "--workers", std::to_string(workers), "--quiet", "--out", dir + "/run",
               "--config", dir + "/k.toml"},
              kRun);
}

std::string Train(const std::string& name, int workers, int k = 3) {
  const std::string dir = FreshDir(name);
  Process p(TrainArgs(dir, workers, k), dir + "/log");
  EXPECT_EQ(p.Wait(120s), 0) << testing::ReadFile(dir + "/log");
  return dir + "/run";
}

// Reference(): the folder of the run of 3 terrains with one worker.
using RobustFitnessRun = ReferenceRunTest<[] { return Train("robust-reference", 1); }>;

TEST_F(RobustFitnessRun, SameParametersWithOneAndThreeWorkersAndOthersThanOneTerrain) {
  uint64_t g = 0;
  const std::string ref = EsParams(Reference(), &g);
  ASSERT_EQ(ref.rfind("missing", 0), std::string::npos) << ref;
  EXPECT_EQ(g, 6u);
  EXPECT_EQ(EsParams(Train("robust-three", 3)), ref);
  EXPECT_NE(EsParams(Train("robust-one-terrain", 1, 1)), ref);
  // 6 episodes per candidate's pair, 3 generations' worth of env steps in the metrics.
  auto c = run::LoadCheckpoint(Reference());
  ASSERT_OK(c);
  EXPECT_EQ(c->episodes(), 6u * (12 * 3) + 2 * 2);  // training, then two evaluations of 2
}

TEST_F(RobustFitnessRun, SameParametersAfterAStopAndResume) {
  const std::string dir = FreshDir("robust-resume");
  auto train = std::make_unique<Process>(TrainArgs(dir, 1, 3), dir + "/log");
  ASSERT_NO_FATAL_FAILURE(StopAfterTwoGenerations(*train, dir + "/run", dir + "/log", 6));
  Process resumed({"train", "--workers", "1", "--quiet", "--out", dir + "/run", "--resume"},
                  dir + "/resume.log");
  ASSERT_EQ(resumed.Wait(120s), 0) << testing::ReadFile(dir + "/resume.log");
  uint64_t g = 0;
  EXPECT_EQ(EsParams(dir + "/run", &g), EsParams(Reference()));
  EXPECT_EQ(g, 6u);
}

}  // namespace
}  // namespace strider
