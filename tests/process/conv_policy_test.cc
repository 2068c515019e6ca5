// A convolutional LSTM policy with leaky ReLU, a softsign mean and clip_scale
// inputs (the keys of configs/a3c_hardcore_conv.toml, in small) through the
// real `strider` binary, over real processes and sockets: a one-learner A3C
// run is a pure function of its config and seed, and its checkpoint is a
// policy `strider inspect`, `evaluate` and `render` run; an ES run of the
// same network ends bit-identical with one and two workers.
#include <fstream>

#include <gtest/gtest.h>

#include "config/a3c_shape.h"
#include "run/a3c_checkpoint.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

constexpr const char* kNetwork =
    "policy = \"lstm\"\nlstm_size = 8\nhistory = 2\nhidden = [16]\nconv = [6, 4]\n"
    "conv_kernels = [3, 2]\nactivation = \"leaky_relu\"\nmean_output = \"softsign\"\n"
    "obs_transform = \"clip_scale\"\n";
constexpr const char* kDescription =
    "policy lstm 8, conv [6, 4] kernels [3, 2], history 2, hidden [16], activation leaky_relu, "
    "mean_output softsign, obs_transform clip_scale";

// `strider ARGS` to its end within `limit`; its exit code, its output in *out.
int Strider(const std::vector<std::string>& args, const std::string& log, std::string* out,
            std::chrono::seconds limit = 120s) {
  std::filesystem::remove(log);
  Process p(args, log);
  const int rc = p.Wait(limit);
  *out = ReadFile(log);
  return rc;
}

// A one-learner A3C run of 6,000 steps (2 walkers, a one-episode evaluation
// every 3,000) into a fresh folder `name`.
std::string TrainA3c(const std::string& name) {
  const std::string dir = FreshDir(name);
  std::ofstream(dir + "/conv.toml") << kNetwork;
  std::string out;
  EXPECT_EQ(Strider({"train",
                     "--algo",
                     "a3c",
                     "--workers",
                     "1",
                     "--quiet",
                     "--out",
                     dir,
                     "--config",
                     dir + "/conv.toml",
                     "--seed",
                     "5",
                     "--total-steps",
                     "6000",
                     "--envs-per-learner",
                     "2",
                     "--eval-every-steps",
                     "3000",
                     "--eval-episodes",
                     "1"},
                    dir + "/log", &out, 180s),
            0)
      << out;
  return dir;
}

std::string A3cParams(const std::string& dir, run::A3cCheckpointData* data) {
  auto c = run::LoadA3cCheckpoint(dir);
  if (!c.ok()) return "missing: " + c.status().message();
  *data = *c;
  return std::string(reinterpret_cast<const char*>(c->message.params().data()),
                     sizeof(float) * static_cast<size_t>(c->message.params_size()));
}

TEST(ConvPolicy, A3cRunIsReproducibleAndItsCheckpointIsAPolicyTheToolsRun) {
  const std::string a = TrainA3c("conv-a3c-a"), b = TrainA3c("conv-a3c-b");
  run::A3cCheckpointData ca, cb;
  const std::string pa = A3cParams(a, &ca);
  EXPECT_EQ(pa, A3cParams(b, &cb));
  EXPECT_GE(ca.message.env_steps(), 6000u);
  EXPECT_EQ(ca.config.conv, (std::vector<int>{6, 4}));
  EXPECT_EQ(ca.config.obs_transform, common::ObsTransform::kClipScale);
  EXPECT_EQ(ca.message.params_size(),
            common::ActorCritic(config::A3cShape(ca.config)).num_params());
  EXPECT_NE(ReadFile(a + "/config.toml").find("conv_kernels = [3, 2]"), std::string::npos);

  std::string out;
  ASSERT_EQ(Strider({"inspect", a}, a + "/inspect.log", &out), 0) << out;
  EXPECT_NE(out.find(kDescription), std::string::npos) << out;
  std::string one, two;
  ASSERT_EQ(Strider({"evaluate", a, "--episodes", "3", "--threads", "1"}, a + "/eval1.log", &one),
            0)
      << one;
  EXPECT_NE(one.find("A3C"), std::string::npos) << one;
  EXPECT_NE(one.find(kDescription), std::string::npos) << one;
  ASSERT_EQ(Strider({"evaluate", a, "--episodes", "3", "--threads", "2"}, a + "/eval2.log", &two),
            0)
      << two;
  const size_t at1 = one.find("episodes="), at2 = two.find("episodes=");
  ASSERT_NE(at1, std::string::npos) << one;
  ASSERT_NE(at2, std::string::npos) << two;
  EXPECT_EQ(one.substr(at1, one.find('\n', at1) - at1), two.substr(at2, two.find('\n', at2) - at2));
  ASSERT_EQ(Strider({"render", a, "--max-steps", "30", "--every", "10", "--scale", "0.2", "--out",
                     a + "/episode.gif"},
                    a + "/render.log", &out),
            0)
      << out;
  EXPECT_GT(std::filesystem::file_size(a + "/episode.gif"), 100u);
}

std::string TrainEs(const std::string& name, int workers) {
  const std::string dir = FreshDir(name);
  std::ofstream(dir + "/conv.toml") << kNetwork << "max_episode_steps = 300\n";
  std::string out;
  EXPECT_EQ(Strider({"train", "--workers", std::to_string(workers), "--quiet", "--out",
                     dir + "/run", "--config", dir + "/conv.toml", "--seed", "7", "--generations",
                     "3", "--population", "8", "--eval-every", "3", "--eval-episodes", "1"},
                    dir + "/log", &out),
            0)
      << out;
  return dir + "/run";
}

TEST(ConvPolicy, EsRunGivesTheSameParametersWithOneAndTwoWorkers) {
  uint64_t g = 0;
  const std::string one = EsParams(TrainEs("conv-es-1", 1), &g);
  EXPECT_EQ(g, 3u);
  EXPECT_EQ(one.size() % 4, 0u);
  EXPECT_GT(one.size(), 4u * (6 * 2 * 3 + 6));  // at least the first convolution
  EXPECT_EQ(EsParams(TrainEs("conv-es-2", 2)), one);
}

}  // namespace
}  // namespace strider
