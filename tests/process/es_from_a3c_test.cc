// ES warm-started from an A3C checkpoint, through the real `strider`
// binary: the run's generation-0 checkpoint holds the A3C walker's
// noise-free policy (its mean network and observation statistics) and
// evaluates exactly as the A3C checkpoint does; an ES run whose network does
// not match the A3C one's is refused, naming both.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h

const std::string kA3cWalker = std::string(STRIDER_SOURCE_DIR) + "/policies/a3c_bipedal_walker.pb";

// The line of `evaluate`'s output that holds the figures.
std::string Figures(const std::string& out) {
  const size_t at = out.find("episodes=");
  return at == std::string::npos ? "none in: " + out : out.substr(at, out.find('\n', at) - at);
}

TEST(EsFromA3c, TheA3cWalkersPolicyStartsTheRunAndEvaluatesAlike) {
  const std::string dir = FreshDir("es-from-a3c");
  // The A3C walker's network: a 64-64 MLP, the default activation and mean.
  std::ofstream(dir + "/es.toml") << "hidden = [64, 64]\npopulation = 8\n";
  const CommandOutput train =
      RunStriderCommand("train --workers 1 --quiet --config " + dir + "/es.toml --generations 0 " +
                        "--init-from " + kA3cWalker + " --out " + dir + "/run");
  ASSERT_EQ(train.exit_code, 0) << train.out << train.err;
  EXPECT_NE((train.out + train.err).find("warm start from " + kA3cWalker), std::string::npos)
      << train.out << train.err;

  const CommandOutput es = RunStriderCommand("evaluate " + dir + "/run --seeds 0:2 --threads 2");
  const CommandOutput a3c =
      RunStriderCommand("evaluate " + kA3cWalker + " --seeds 0:2 --threads 2");
  ASSERT_EQ(es.exit_code, 0) << es.out << es.err;
  ASSERT_EQ(a3c.exit_code, 0) << a3c.out << a3c.err;
  EXPECT_EQ(Figures(es.out + es.err), Figures(a3c.out + a3c.err));
  EXPECT_NE(Figures(a3c.out + a3c.err).find("mean=3"), std::string::npos)  // it walks: above 300
      << a3c.out << a3c.err;
  EXPECT_NE(
      (es.out + es.err)
          .find("(ES generation 0, BipedalWalker-v3, policy mlp, history 1, hidden [64, 64])"),
      std::string::npos)
      << es.out << es.err;
}

TEST(EsFromA3c, ADifferentNetworkIsRefusedNamingBoth) {
  const std::string dir = FreshDir("es-from-a3c-bad");
  // ES's default network, 40-40.
  const CommandOutput r =
      RunStriderCommand("train --workers 1 --quiet --generations 0 --init-from " + kA3cWalker +
                        " --out " + dir + "/run");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string all = r.out + r.err;
  EXPECT_NE(all.find("cannot warm-start from " + kA3cWalker), std::string::npos) << all;
  EXPECT_NE(all.find("hidden [64, 64]"), std::string::npos) << all;
  EXPECT_NE(all.find("hidden [40, 40]"), std::string::npos) << all;
}

}  // namespace
}  // namespace strider
