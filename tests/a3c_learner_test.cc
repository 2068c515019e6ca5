// The A3C learner on its own (and with the parameter server's rules in one
// process, no sockets): rollout shapes, determinism, and a short seeded run
// that learns.
#include "worker/a3c_learner.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "bench/local_a3c.h"
#include "common/es_seeds.h"

namespace strider::worker {
namespace {

common::A3cConfig SmallConfig() {
  common::A3cConfig c;
  c.envs_per_learner = 4;
  c.n_steps = 8;
  return c;
}

TEST(A3cLearner, RolloutGradientHasTheModelsSizeAndCountsSteps) {
  A3cLearner learner(SmallConfig(), 0);
  const auto init = learner.model().InitParams(1);
  const auto r = learner.Rollout({init.begin(), init.end()});
  EXPECT_EQ(r.steps, 32);
  EXPECT_EQ(static_cast<int>(r.gradient.size()), learner.model().num_params());
  for (double g : r.gradient) ASSERT_TRUE(std::isfinite(g));
  const common::ObsStats s = learner.TakeObsStats();
  EXPECT_EQ(s.count, 32);
  EXPECT_EQ(learner.TakeObsStats().count, 0);  // taken
}

TEST(A3cLearner, SameParametersGiveTheSameRolloutsAndOtherLearnersDiffer) {
  const common::A3cConfig c = SmallConfig();
  A3cLearner a(c, 0), b(c, 0), other(c, 1);
  const auto init = a.model().InitParams(1);
  const std::vector<double> p(init.begin(), init.end());
  for (int k = 0; k < 5; ++k) {
    const auto ra = a.Rollout(p), rb = b.Rollout(p), ro = other.Rollout(p);
    ASSERT_EQ(ra.gradient, rb.gradient) << "rollout " << k;
    ASSERT_NE(ra.gradient, ro.gradient) << "rollout " << k;
  }
}

// The first thing A2C learns on the walker is to stop falling at once: the
// early episodes last about 100-200 steps, those after 200,000 steps many
// hundreds. The bound (3x) leaves room for the run's ups and downs. The
// learner pushes to the parameter server's rules in the same process
// (LocalA3c), which publishes the merged statistics' normaliser after every
// push, as the parameter server does.
TEST(A3cLearner, ShortSeededRunLearnsToStayUp) {
  common::A3cConfig c;  // the defaults, but 8 environments x 8 steps per push
  c.envs_per_learner = 8;
  bench::LocalA3c local(c);
  std::vector<int> lengths;
  for (uint64_t u = 1; u <= 3125; ++u) {  // 200,000 env steps
    const auto step = local.Step();
    const auto& r = step.rollout;
    lengths.insert(lengths.end(), r.finished_lengths.begin(), r.finished_lengths.end());
    ASSERT_EQ(step.outcome, coordinator::PushOutcome::kApplied);
  }
  ASSERT_GE(lengths.size(), 30u);
  auto mean = [](auto begin, auto end) {
    double s = 0;
    for (auto it = begin; it != end; ++it) s += *it;
    return s / static_cast<double>(end - begin);
  };
  const double first = mean(lengths.begin(), lengths.begin() + 20);
  const double last = mean(lengths.end() - 10, lengths.end());
  std::printf("episode length: first 20 %.0f, last 10 %.0f\n", first, last);
  EXPECT_GT(last, 3 * first);
}

}  // namespace
}  // namespace strider::worker
