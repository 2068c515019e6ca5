// The ES cluster end to end, with real processes over real ZeroMQ sockets:
// the same config and seed give bit-identical parameters whatever the number
// of workers, when a worker is SIGKILLed mid-generation, when workers join
// mid-run, when the coordinator is stopped and resumed, and when a finished
// run is lengthened on --resume.
#include <fcntl.h>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/reference_run.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// A short run: 4 generations of 24 episodes, evaluation on generation 0 and 3.
const std::vector<std::string> kRun =
    EsFlags({.seed = 7, .generations = 4, .population = 24, .eval_every = 3, .eval_episodes = 2});

std::string Train(const std::string& name, int workers) {
  const std::string dir = FreshDir(name);
  Process p(With({"train", "--workers", std::to_string(workers), "--quiet", "--out", dir}, kRun),
            dir + "/log");
  EXPECT_EQ(p.Wait(120s), 0) << testing::ReadFile(dir + "/log");
  return dir;
}

// Reference(): the parameters of the run with one worker.
using EsCluster = ReferenceRunTest<[] { return EsParams(Train("reference", 1)); }>;

TEST_F(EsCluster, ReferenceRunFinishesAllGenerations) {
  uint64_t g = 0;
  const std::string dir = FreshDir("finishes");
  Process p(With({"train", "--workers", "1", "--quiet", "--out", dir}, kRun), dir + "/log");
  ASSERT_EQ(p.Wait(120s), 0);
  EXPECT_EQ(EsParams(dir, &g), Reference());
  EXPECT_EQ(g, 4u);
  const std::string metrics = testing::ReadFile(dir + "/metrics.jsonl");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 4);
}

TEST_F(EsCluster, SameParametersWithTwoAndFourWorkers) {
  EXPECT_EQ(EsParams(Train("two", 2)), Reference());
  EXPECT_EQ(EsParams(Train("four", 4)), Reference());
}

// A coordinator alone, with fast failure detection, and workers started apart.
struct Cluster {
  std::string dir;
  std::unique_ptr<Process> coordinator;
  std::string endpoint;
  explicit Cluster(const std::string& name, std::vector<std::string> extra = {}) {
    dir = FreshDir(name);
    std::ofstream(dir + "/fast.toml") << "heartbeat_ms = 100\nlease_ms = 3000\n";
    coordinator = std::make_unique<Process>(
        With(With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir,
                   "--config", dir + "/fast.toml"},
                  kRun),
             extra),
        dir + "/coordinator.log");
    endpoint = testing::WaitForFile(dir + "/endpoint", 10s);
  }
  std::unique_ptr<Process> Worker(const std::string& name) {
    return std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", endpoint, "--name", name},
        dir + "/" + name + ".log");
  }
};

// Waits until metrics.jsonl lists at least `n` generations.
bool WaitForGenerations(const std::string& dir, int n, std::chrono::milliseconds timeout) {
  return testing::WaitFor(dir + "/metrics.jsonl", "\n", static_cast<size_t>(n), timeout) >= 0;
}

TEST_F(EsCluster, SameParametersWhenAWorkerIsKilledMidGeneration) {
  Cluster c("killed");
  ASSERT_FALSE(c.endpoint.empty());
  auto victim = c.Worker("victim");
  auto survivor = c.Worker("survivor");
  ASSERT_TRUE(WaitForGenerations(c.dir, 1, 60s));
  std::this_thread::sleep_for(100ms);  // inside generation 1
  victim->Signal(SIGKILL);
  ASSERT_EQ(c.coordinator->Wait(120s), 0) << testing::ReadFile(c.dir + "/coordinator.log");
  EXPECT_EQ(EsParams(c.dir), Reference());
  // The victim's units were redone one way or the other: reassigned once it
  // was presumed dead (300 ms of silence), or, on a machine where the rest of
  // the run takes less than that, backed up on the idle survivor first (the
  // Liveness tests hold the first way to its bound).
  int backed_up = 0;
  std::ifstream metrics(c.dir + "/metrics.jsonl");
  for (std::string line; std::getline(metrics, line);) {
    const auto row = nlohmann::json::parse(line);
    if (row["generation"].get<int>() >= 1) backed_up += row["units_backed_up"].get<int>();
  }
  const bool presumed_dead =
      testing::ReadFile(c.dir + "/coordinator.log").find("presumed dead") != std::string::npos;
  EXPECT_TRUE(presumed_dead || backed_up > 0) << testing::ReadFile(c.dir + "/coordinator.log");
}

TEST_F(EsCluster, SameParametersWhenWorkersJoinMidRun) {
  Cluster c("join");
  ASSERT_FALSE(c.endpoint.empty());
  auto first = c.Worker("first");
  ASSERT_TRUE(WaitForGenerations(c.dir, 1, 60s));
  auto second = c.Worker("second");
  auto third = c.Worker("third");
  ASSERT_EQ(c.coordinator->Wait(120s), 0);
  EXPECT_EQ(EsParams(c.dir), Reference());
}

TEST_F(EsCluster, SameParametersAfterCoordinatorStopAndResume) {
  Cluster c("resume");
  ASSERT_FALSE(c.endpoint.empty());
  auto w = c.Worker("w");
  ASSERT_TRUE(WaitForGenerations(c.dir, 2, 60s));
  c.coordinator->Signal(SIGTERM);
  ASSERT_EQ(c.coordinator->Wait(30s), 0);
  uint64_t stopped_at = 0;
  EsParams(c.dir, &stopped_at);
  EXPECT_GE(stopped_at, 2u);
  EXPECT_LT(stopped_at, 4u);
  // Resume on the same folder; the worker reconnects by itself.
  Process resumed({"coordinator", "--bind", c.endpoint, "--quiet", "--out", c.dir, "--resume"},
                  c.dir + "/coordinator.log");
  ASSERT_EQ(resumed.Wait(120s), 0) << testing::ReadFile(c.dir + "/coordinator.log");
  uint64_t g = 0;
  EXPECT_EQ(EsParams(c.dir, &g), Reference());
  EXPECT_EQ(g, 4u);
  const std::string metrics = testing::ReadFile(c.dir + "/metrics.jsonl");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 4);  // no generation twice
}

// A finished run lengthened on --resume (--generations 4 on a run of 2) goes
// on as if it had been given 4 from the start: the 4-generation reference's
// parameters, a metrics row a generation, and evaluated as the resume asked
// (--eval-every: what it measures may change). The same command again with
// --resume added (a requeued job, a new pod) is accepted and changes nothing;
// a setting that differs from the saved one, by flag or --config, is refused
// with both values and what to do, and so is a length not past the
// generations done, each leaving the run as it was.
TEST_F(EsCluster, AFinishedRunLengthenedOnResumeEndsAsTheLongerRun) {
  const std::string dir = FreshDir("lengthened");
  const auto command = [&](int generations) {
    return With({"train", "--workers", "1", "--quiet", "--out", dir},
                EsFlags({.seed = 7,
                         .generations = generations,
                         .population = 24,
                         .eval_every = 3,
                         .eval_episodes = 2}));
  };
  Process first(command(2), dir + "/log");
  ASSERT_EQ(first.Wait(120s), 0) << testing::ReadFile(dir + "/log");
  const std::string done = EsParams(dir);
  // `args` with --resume: exits `exit_code`, its log says `says`, the run as it was.
  const auto resume = [&](const std::vector<std::string>& args, int exit_code,
                          const std::string& says) {
    const std::string log = dir + "/again.log";
    Process p(With(args, {"--resume"}), log);
    EXPECT_EQ(p.Wait(60s), exit_code) << testing::ReadFile(log);
    EXPECT_NE(testing::ReadFile(log).find(says), std::string::npos) << testing::ReadFile(log);
    EXPECT_EQ(EsParams(dir), done);
  };
  const std::vector<std::string> bare = {"train", "--workers", "1", "--quiet", "--out", dir};
  resume(command(2), 0, "resumed run");
  resume(With(bare, {"--sigma", "0.5"}), 2, "the command asks for sigma = 0.5 (the run's: 0.05)");
  std::ofstream(dir + "/other.toml") << "population = 32\n";
  resume(With(bare, {"--config", dir + "/other.toml"}), 2,
         "population = 32 (the run's: 24); a resumed run keeps the configuration its checkpoint "
         "saved, but for its length (generations) and what it measures and when (eval_every, "
         "eval_episodes, checkpoint_every, lease_ms, heartbeat_ms): drop those, or start a new "
         "run from this one's policy with --init-from " +
             dir + "/checkpoints/latest.pb");
  resume(With(bare, {"--generations", "1"}), 2,
         "generations 1 is not more than the 2 the run has done");

  // Longer, and evaluated every generation from here: what is measured
  // changes, what is trained does not.
  Process longer(With(bare, {"--generations", "4", "--eval-every", "1", "--resume"}),
                 dir + "/longer.log");
  ASSERT_EQ(longer.Wait(120s), 0) << testing::ReadFile(dir + "/longer.log");
  const std::string said = testing::ReadFile(dir + "/longer.log");
  EXPECT_NE(said.find("generations changed from 2 to 4"), std::string::npos) << said;
  EXPECT_NE(said.find("eval_every changed from 3 to 1"), std::string::npos) << said;
  const std::string saved = testing::ReadFile(dir + "/config.toml");  // the run's config now
  EXPECT_NE(saved.find("\ngenerations = 4\n"), std::string::npos) << saved;
  EXPECT_NE(saved.find("\neval_every = 1\n"), std::string::npos) << saved;
  uint64_t g = 0;
  EXPECT_EQ(EsParams(dir, &g), Reference());
  EXPECT_EQ(g, 4u);
  std::ifstream metrics(dir + "/metrics.jsonl");
  std::vector<bool> evaluated;
  for (std::string line; std::getline(metrics, line);) {
    evaluated.push_back(nlohmann::json::parse(line)["eval_return"].is_number());
  }
  EXPECT_EQ(evaluated, (std::vector<bool>{true, true, true, true}));  // 2: only with eval_every 1
}

// A stop in the middle of a generation (SIGTERM while its results come in:
// a Slurm job's time limit, a requeue, a pod's eviction) checkpoints the run
// as of that generation's start, counters included: the resumed run computes
// the generation again, so that its env steps and episodes end equal to an
// uninterrupted run's instead of counting the interrupted part twice. A
// generation of 64 episodes on one worker lasts long enough (about 1 s) for
// the stop 200 ms into it to come with some of its results in.
TEST(EsClusterStop, SameCountsAfterAStopInMidGeneration) {
  const std::vector<std::string> run = {"--seed",       "5",  "--generations", "3",
                                        "--population", "64", "--eval-every",  "0"};
  const std::string ref = FreshDir("mid-reference");
  std::ofstream(ref + "/every.toml") << "checkpoint_every = 1\n";  // keeps gen-000001.pb
  Process train(
      With({"train", "--workers", "1", "--quiet", "--out", ref, "--config", ref + "/every.toml"},
           run),
      ref + "/log");
  ASSERT_EQ(train.Wait(120s), 0) << testing::ReadFile(ref + "/log");

  const std::string dir = FreshDir("mid-stop");
  Process coordinator(
      With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir}, run),
      dir + "/coordinator.log");
  const std::string endpoint = testing::WaitForFile(dir + "/endpoint", 10s);
  ASSERT_FALSE(endpoint.empty());
  Process worker({"worker", "--connect", endpoint}, dir + "/worker.log");
  ASSERT_TRUE(WaitForGenerations(dir, 1, 60s));
  std::this_thread::sleep_for(200ms);  // inside generation 1, some of its results in
  coordinator.Signal(SIGTERM);
  ASSERT_EQ(coordinator.Wait(30s), 0);
  auto stopped = run::LoadCheckpoint(dir);
  ASSERT_TRUE(stopped.ok()) << stopped.status().message();
  ASSERT_EQ(stopped->generation(), 1u) << "the stop did not come inside generation 1";
  auto gen1 = run::LoadCheckpoint(ref + "/checkpoints/gen-000001.pb");
  ASSERT_TRUE(gen1.ok()) << gen1.status().message();
  EXPECT_EQ(stopped->env_steps(), gen1->env_steps()) << "the stop counted part of generation 1";
  EXPECT_EQ(stopped->episodes(), gen1->episodes());

  Process resumed({"coordinator", "--bind", endpoint, "--quiet", "--out", dir, "--resume"},
                  dir + "/coordinator.log");
  ASSERT_EQ(resumed.Wait(120s), 0) << testing::ReadFile(dir + "/coordinator.log");
  auto a = run::LoadCheckpoint(dir);
  auto b = run::LoadCheckpoint(ref);
  ASSERT_OK(a);
  ASSERT_OK(b);
  EXPECT_EQ(a->generation(), 3u);
  EXPECT_EQ(EsParams(dir), EsParams(ref));
  EXPECT_EQ(a->env_steps(), b->env_steps());
  EXPECT_EQ(a->episodes(), b->episodes());
}

// A hardcore run with a terrain curriculum, 3 generations from difficulty 0:
// the workers compute each generation's terrain from (config, generation),
// so one and two workers end bit-identical, and the run differs from the same
// run without a curriculum. The coordinator reports the same difficulties.
std::string TrainHardcore(const std::string& name, int workers, const std::string& toml) {
  const std::string dir = FreshDir(name);
  std::ofstream(dir + "/hardcore.toml") << "hardcore = true\n" << toml;
  Process p(
      With(
          {"train", "--workers", std::to_string(workers), "--quiet", "--out", dir, "--config",
           dir + "/hardcore.toml"},
          EsFlags(
              {.seed = 7, .generations = 3, .population = 8, .eval_every = 2, .eval_episodes = 1})),
      dir + "/log");
  EXPECT_EQ(p.Wait(120s), 0) << testing::ReadFile(dir + "/log");
  return dir;
}

// The hardcore runs of `toml` with one worker and with two (folders name1,
// name2), which must end bit-identical, and of `without` with one (no_name),
// which must not; *one and *two are the first two's folders.
void TrainWithAndWithout(const std::string& name, const std::string& toml,
                         const std::string& without, std::string* one, std::string* two) {
  *one = TrainHardcore(name + "1", 1, toml);
  *two = TrainHardcore(name + "2", 2, toml);
  const std::string none = TrainHardcore(std::string("no_").append(name), 1, without);
  ASSERT_EQ(EsParams(*one).rfind("missing", 0), std::string::npos) << EsParams(*one);
  EXPECT_EQ(EsParams(*two), EsParams(*one));
  EXPECT_NE(EsParams(none), EsParams(*one));
}

TEST(EsClusterCurriculum, SameParametersWithOneAndTwoWorkers) {
  const std::string curriculum = "curriculum_start = 0.0\ncurriculum_generations = 3\n";
  std::string one, two;
  ASSERT_NO_FATAL_FAILURE(TrainWithAndWithout("curriculum", curriculum, "", &one, &two));
  const std::string metrics = testing::ReadFile(one + "/metrics.jsonl");
  std::vector<double> difficulty;
  std::istringstream rows(metrics);
  for (std::string row; std::getline(rows, row);) {
    difficulty.push_back(nlohmann::json::parse(row)["train_difficulty"].get<double>());
  }
  EXPECT_EQ(difficulty, (std::vector<double>{0.0, 1.0 / 3, 2.0 / 3}));
}

// Half the pairs on a stump-only course ramped from 0 (config/curriculum.h's
// EsMixPair picks them from their seeds): the same bits with one and two
// workers, other bits than without it, and its difficulty in the metrics.
TEST(EsClusterCurriculum, MixCourseSameParametersWithOneAndTwoWorkers) {
  const std::string mix =
      "curriculum_generations = 3\nmix_share = 0.5\nmix_obstacles = [\"stump\"]\n"
      "mix_curriculum_start = 0.0\n";
  std::string one, two;
  ASSERT_NO_FATAL_FAILURE(
      TrainWithAndWithout("mix", mix, "curriculum_generations = 3\n", &one, &two));
  std::vector<double> main_course, mix_course;
  std::istringstream rows(testing::ReadFile(two + "/metrics.jsonl"));
  for (std::string row; std::getline(rows, row);) {
    const auto j = nlohmann::json::parse(row);
    main_course.push_back(j["train_difficulty"].get<double>());
    mix_course.push_back(j["mix_difficulty"].get<double>());
  }
  EXPECT_EQ(main_course, (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(mix_course, (std::vector<double>{0.0, 1.0 / 3, 2.0 / 3}));
}

}  // namespace
}  // namespace strider
