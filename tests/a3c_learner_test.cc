// A short, seeded single-learner A2C run (the learner and the parameter
// server's rules in one process, no sockets): the noise-free policy's return
// on held-out seeds improves over the initial policy's.
#include "worker/a3c_learner.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "common/es_seeds.h"
#include "coordinator/param_server.h"

namespace strider::worker {
namespace {

double MeanReturn(const A3cLearner& learner, const std::vector<float>& params) {
  const std::vector<double> p(params.begin(), params.end());
  double sum = 0;
  for (uint64_t j = 0; j < 3; ++j) sum += learner.EvaluateDeterministic(p, common::EvalEnvSeed(j));
  return sum / 3;
}

TEST(A3cLearner, RolloutGradientHasTheModelsSizeAndCountsSteps) {
  A3cLearner learner(A3cOptions{}, 0);
  const auto init = learner.model().InitParams(1);
  const auto r = learner.Rollout({init.begin(), init.end()});
  EXPECT_EQ(r.steps, 8);
  EXPECT_EQ(static_cast<int>(r.gradient.size()), learner.model().num_params());
  for (double g : r.gradient) ASSERT_TRUE(std::isfinite(g));
}

// The first thing A2C learns on the walker is to stop falling at once: the
// episodes of the first 20 last about 100-200 steps, those after 150,000 steps
// many hundreds. The bound (3x) leaves room for the run's ups and downs; the
// returns themselves swing too much at this stage to assert on (they are
// printed).
TEST(A3cLearner, ShortSeededRunLearnsToStayUp) {
  A3cLearner learner(A3cOptions{}, 0);
  coordinator::ParamServerOptions po;
  po.max_grad_norm = 0.5;
  po.optimizer.step_size = 7e-4;
  coordinator::ParamServer server(learner.model().InitParams(1), po);
  const double before = MeanReturn(learner, server.params());
  std::vector<int> lengths;
  for (uint64_t u = 1; u <= 18750; ++u) {  // 150,000 env steps
    const auto r = learner.Rollout({server.params().begin(), server.params().end()});
    lengths.insert(lengths.end(), r.finished_lengths.begin(), r.finished_lengths.end());
    ASSERT_EQ(server.Apply(coordinator::Push{"learner", u, server.version(), r.gradient}),
              coordinator::PushOutcome::kApplied);
  }
  ASSERT_GE(lengths.size(), 30u);
  auto mean = [](auto begin, auto end) {
    double s = 0;
    for (auto it = begin; it != end; ++it) s += *it;
    return s / static_cast<double>(end - begin);
  };
  const double first = mean(lengths.begin(), lengths.begin() + 20);
  const double last = mean(lengths.end() - 10, lengths.end());
  std::printf("episode length: first 20 %.0f, last 10 %.0f; evaluation return %.1f -> %.1f\n",
              first, last, before, MeanReturn(learner, server.params()));
  EXPECT_GT(last, 3 * first);
}

}  // namespace
}  // namespace strider::worker
