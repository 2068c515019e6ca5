// The A3C learner on its own (and with the parameter server's rules in one
// process, no sockets): rollout shapes, determinism, the observation history
// and the LSTM state it carries, and short seeded runs that learn.
#include "worker/a3c_learner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "bench/local_a3c.h"
#include "common/es_seeds.h"
#include "common/normalizer.h"
#include "common/policy_runner.h"
#include "config/a3c_shape.h"
#include "tests/support/status_matchers.h"

namespace strider::worker {
namespace {

config::A3cConfig SmallConfig() {
  config::A3cConfig c;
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

// env_reward_clip clips the env's reward before anything else: with no
// normalisation and a discount of almost 0, each row's return is the reward
// trained on, so the clipped run's returns are the plain run's, clipped, on
// the same trajectory (the actions do not depend on the rewards). The true
// returns of the episodes stay unclipped.
TEST(A3cLearner, EnvRewardClipClipsTheRewardsTrainedOnOnly) {
  config::A3cConfig c = SmallConfig();
  c.normalize_rewards = false;
  c.gamma = 1e-12;
  c.n_steps = 64;  // 256 steps: some rewards beyond the clip
  config::A3cConfig clipped = c;
  clipped.env_reward_clip = 0.02;
  ASSERT_OK(config::ValidateA3cConfig(clipped));
  A3cLearner plain_learner(c, 0), clipped_learner(clipped, 0);
  const auto init = plain_learner.model().InitParams(1);
  const std::vector<double> params(init.begin(), init.end());
  const auto plain = plain_learner.Rollout(params);
  const auto clip = clipped_learner.Rollout(params);
  ASSERT_EQ(plain.batch.returns.size(), clip.batch.returns.size());
  EXPECT_TRUE(plain.batch.obs == clip.batch.obs);
  int beyond = 0;
  for (Eigen::Index i = 0; i < plain.batch.returns.size(); ++i) {
    const double r = plain.batch.returns(i);
    beyond += std::abs(r) > 0.021;
    EXPECT_NEAR(clip.batch.returns(i), std::clamp(r, -0.02, 0.02), 1e-9) << "row " << i;
  }
  EXPECT_GT(beyond, 0) << "no reward beyond the clip: the test checks nothing";
  EXPECT_EQ(plain.finished_returns, clip.finished_returns);
}

config::A3cConfig LstmConfig() {
  config::A3cConfig c = SmallConfig();
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 8;
  c.history = 2;
  c.hidden = {16};
  return c;
}

// The source's architecture in small: convolutions before the cell, leaky
// ReLU hidden layers, a softsign mean, clip_scale inputs.
config::A3cConfig ConvLstmConfig() {
  config::A3cConfig c = LstmConfig();
  c.conv = {4, 3};
  c.conv_kernels = {3, 2};
  c.activation = common::Activation::kLeakyRelu;
  c.mean_output = common::MeanOutput::kSoftsign;
  c.obs_transform = common::ObsTransform::kClipScale;
  return c;
}

// ES's mixture of two LSTM experts and a gate, in small.
config::A3cConfig MixtureConfig() {
  config::A3cConfig c = LstmConfig();
  c.policy = common::PolicyKind::kMixture;
  c.gate_hidden = 4;
  return c;
}

enum class Kind { kMlp, kLstm, kConvLstm, kMixture };

class A3cLearnerKinds : public ::testing::TestWithParam<Kind> {
 protected:
  config::A3cConfig Config() const {
    switch (GetParam()) {
      case Kind::kMlp:
        return SmallConfig();
      case Kind::kLstm:
        return LstmConfig();
      case Kind::kConvLstm:
        return ConvLstmConfig();
      case Kind::kMixture:
        break;
    }
    return MixtureConfig();
  }
};

TEST_P(A3cLearnerKinds, SameParametersGiveTheSameRolloutsAndOtherLearnersDiffer) {
  const config::A3cConfig c = Config();
  A3cLearner a(c, 0), b(c, 0), other(c, 1);
  const auto init = a.model().InitParams(1);
  const std::vector<double> p(init.begin(), init.end());
  for (int k = 0; k < 5; ++k) {
    const auto ra = a.Rollout(p), rb = b.Rollout(p), ro = other.Rollout(p);
    ASSERT_EQ(ra.gradient, rb.gradient) << "rollout " << k;
    ASSERT_NE(ra.gradient, ro.gradient) << "rollout " << k;
  }
  for (uint64_t seed : {3u, 4u}) {
    EXPECT_EQ(a.EvaluateDeterministic(p, seed), b.EvaluateDeterministic(p, seed));
  }
}

TEST_P(A3cLearnerKinds, RolloutGradientIsFiniteAndOfTheModelsSize) {
  A3cLearner learner(Config(), 0);
  const auto init = learner.model().InitParams(1);
  EXPECT_EQ(learner.model().recurrent(), GetParam() != Kind::kMlp);
  EXPECT_EQ(learner.model().shape().obs_dim, 24 * Config().history);
  for (int k = 0; k < 3; ++k) {
    const auto r = learner.Rollout({init.begin(), init.end()});
    EXPECT_EQ(r.steps, 32);
    ASSERT_EQ(static_cast<int>(r.gradient.size()), learner.model().num_params());
    for (double g : r.gradient) ASSERT_TRUE(std::isfinite(g));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, A3cLearnerKinds,
                         ::testing::Values(Kind::kMlp, Kind::kLstm, Kind::kConvLstm,
                                           Kind::kMixture),
                         [](const auto& kind) {
                           return kind.param == Kind::kMlp        ? "Mlp"
                                  : kind.param == Kind::kLstm     ? "Lstm"
                                  : kind.param == Kind::kConvLstm ? "ConvLstm"
                                                                  : "Mixture";
                         });

// The noise-free A3C policy is an ES policy: over a whole episode the
// learner's deterministic evaluation (double precision, its own input
// transform, stacking and LSTM state) and the ES policy runner on
// PolicyConfigOf (float, DetTanh) given the first policy_params() parameters
// take the same actions to 1e-5, for each kind (with the convolutions, leaky
// ReLU, softsign and clip_scale too; and the mixture, both experts' states).
TEST_P(A3cLearnerKinds, DeterministicPolicyIsTheEsRunnersPolicy) {
  config::A3cConfig c = Config();
  c.history = 3;
  A3cLearner learner(c, 0);
  std::vector<float> init = learner.model().InitParams(2);
  // Away from the initial near-zero mean: actions of order 1.
  std::vector<float> jitter(init.size());
  common::NoiseSource(9).Fill(0, 0, jitter.data(), jitter.size());
  for (size_t k = 0; k < init.size(); ++k) init[k] += 0.15f * jitter[k];
  const std::vector<double> p(init.begin(), init.end());
  std::vector<float> mean(24), sd(24);
  for (int k = 0; k < 24; ++k) {
    mean[static_cast<size_t>(k)] = 0.1f * static_cast<float>(k % 5);
    sd[static_cast<size_t>(k)] = 0.5f + 0.1f * static_cast<float>(k % 3);
  }
  learner.SetNormalizer(mean, sd);
  std::vector<env::Action> actions;
  learner.EvaluateDeterministic(p, 7, &actions);
  ASSERT_GT(actions.size(), 20u);

  common::PolicyRunner runner(config::PolicyConfigOf(c));
  ASSERT_EQ(runner.num_params(), learner.model().policy_params());
  ASSERT_EQ(runner.network().kind(), c.policy);
  const std::vector<float> policy(init.begin(), init.begin() + runner.num_params());
  common::ObsNormalizer normalizer(24);
  normalizer.Set(mean, sd);
  // The same episode: the walker replays the learner's actions.
  env::BipedalWalker walker(env::WalkerOptions{});
  env::Observation obs = walker.Reset(7);
  double worst = 0, largest = 0;
  for (size_t t = 0; t < actions.size(); ++t) {
    const common::PolicyAction a =
        t == 0 ? runner.Reset(policy.data(), normalizer, obs.data()) : runner.Act(obs.data());
    for (int k = 0; k < 4; ++k) {
      worst =
          std::max(worst, std::abs(a[static_cast<size_t>(k)] - actions[t][static_cast<size_t>(k)]));
      largest = std::max(largest, std::abs(actions[t][static_cast<size_t>(k)]));
    }
    const auto r = walker.Step(actions[t]);
    ASSERT_OK(r);
    obs = r->obs;
  }
  std::printf("%zu steps: largest difference %.2g, largest action %.2f\n", actions.size(), worst,
              largest);
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(largest, 0.3);  // the actions were not all near 0
}

// Each environment's rows, rollout after rollout, as one sequence: the input
// of a step is the previous step's shifted by one observation with the new
// one last, and an episode's first step is its reset observation after
// zeros (common::ObservationHistory, as ES's runner stacks).
TEST(A3cLearner, StacksTheLastHistoryNormalisedObservations) {
  config::A3cConfig c = SmallConfig();
  c.history = 3;
  c.envs_per_learner = 2;
  A3cLearner learner(c, 0);
  const auto init = learner.model().InitParams(1);
  const std::vector<double> p(init.begin(), init.end());
  const int n = c.n_steps, o = 24, k = 3 * 24;
  std::vector<std::vector<Eigen::RowVectorXd>> rows(2);
  std::vector<std::vector<bool>> ends(2);
  for (int r = 0; r < 30; ++r) {  // 240 steps per environment: several episodes
    const auto out = learner.Rollout(p);
    ASSERT_EQ(out.batch.obs.cols(), k);
    for (int e = 0; e < 2; ++e) {
      for (int t = 0; t < n; ++t) {
        rows[e].push_back(out.batch.obs.row(e * n + t));
        ends[e].push_back(out.batch.ends[static_cast<size_t>(e * n + t)]);
      }
    }
  }
  // The first input: the normalised reset observation of the environment's
  // first episode, after two slots of zeros.
  const common::ObsNormalizer identity(24);
  int episodes = 0;
  for (int e = 0; e < 2; ++e) {
    env::BipedalWalker walker(env::WalkerOptions{});
    const env::Observation first = walker.Reset(common::TrainEnvSeed(c.seed, 0, e));
    env::Observation normed{};
    identity.Apply(first.data(), normed.data());
    for (int j = 0; j < o; ++j) EXPECT_EQ(rows[e][0](2 * o + j), normed[static_cast<size_t>(j)]);
    for (size_t t = 0; t < rows[e].size(); ++t) {
      const bool start = t == 0 || ends[e][t - 1];
      episodes += start;
      if (start) {
        ASSERT_TRUE(rows[e][t].head(2 * o).isZero()) << "env " << e << " step " << t;
      } else {
        ASSERT_EQ(rows[e][t].head(2 * o), rows[e][t - 1].tail(2 * o))
            << "env " << e << " step " << t;
      }
    }
  }
  EXPECT_GE(episodes, 4);  // the boundaries were exercised
}

// The LSTM state a rollout starts from is the one the previous rollout's
// steps ended in (stepping the model over its inputs, reset to 0 after each
// episode end), and 0 before the first; for an LSTM and for a mixture, whose
// state is both experts' (E x 2H).
void ExpectTheStateCarriedAcrossRollouts(const config::A3cConfig& c) {
  A3cLearner learner(c, 0);
  const common::ActorCritic& model = learner.model();
  const auto init = model.InitParams(1);
  const std::vector<double> p(init.begin(), init.end());
  const int n = c.n_steps, e_count = c.envs_per_learner;
  auto previous = learner.Rollout(p);
  const int width = c.policy == common::PolicyKind::kMixture ? 2 * c.lstm_size : c.lstm_size;
  EXPECT_EQ(previous.batch.initial.h.cols(), width);
  EXPECT_EQ(previous.batch.initial.c.cols(), width);
  EXPECT_TRUE(previous.batch.initial.h.isZero());
  EXPECT_TRUE(previous.batch.initial.c.isZero());
  int carried = 0, reset = 0;
  for (int r = 0; r < 25; ++r) {
    common::LstmState s = previous.batch.initial;
    Eigen::MatrixXd x(e_count, model.shape().obs_dim), mean;
    Eigen::VectorXd value;
    std::vector<bool> ended(static_cast<size_t>(e_count), false);
    for (int t = 0; t < n; ++t) {
      for (int e = 0; e < e_count; ++e) x.row(e) = previous.batch.obs.row(e * n + t);
      model.Step(p, x, &s, &mean, &value);
      for (int e = 0; e < e_count; ++e) {
        if (previous.batch.ends[static_cast<size_t>(e * n + t)]) {
          s.h.row(e).setZero();
          s.c.row(e).setZero();
          ended[static_cast<size_t>(e)] = true;
        }
      }
    }
    const auto next = learner.Rollout(p);
    ASSERT_EQ(next.batch.initial.h, s.h) << "rollout " << r;
    ASSERT_EQ(next.batch.initial.c, s.c) << "rollout " << r;
    for (int e = 0; e < e_count; ++e) {
      carried += !next.batch.initial.h.row(e).isZero();
      reset += ended[static_cast<size_t>(e)];
    }
    previous = next;
  }
  EXPECT_GT(carried, 50);
  EXPECT_GT(reset, 0);
}

TEST(A3cLearner, CarriesTheLstmStateAcrossRolloutsAndResetsItAtEpisodeStart) {
  ExpectTheStateCarriedAcrossRollouts(LstmConfig());
}

TEST(A3cLearner, CarriesBothExpertsStatesAcrossRolloutsAndResetsThemAtEpisodeStart) {
  ExpectTheStateCarriedAcrossRollouts(MixtureConfig());
}

// Episode lengths of a one-learner run of `pushes` pushes: the mean of the
// first 20 and of the last 10 that ended.
std::pair<double, double> FirstAndLastLengths(const config::A3cConfig& c, int pushes) {
  bench::LocalA3c local(c);
  std::vector<int> lengths;
  for (int u = 1; u <= pushes; ++u) {
    const auto step = local.Step();
    const auto& r = step.rollout;
    lengths.insert(lengths.end(), r.finished_lengths.begin(), r.finished_lengths.end());
    EXPECT_EQ(step.outcome, coordinator::PushOutcome::kApplied);
  }
  EXPECT_GE(lengths.size(), 30u);
  if (lengths.size() < 30) return {0, 0};
  auto mean = [](auto begin, auto end) {
    double s = 0;
    for (auto it = begin; it != end; ++it) s += *it;
    return s / static_cast<double>(end - begin);
  };
  return {mean(lengths.begin(), lengths.begin() + 20), mean(lengths.end() - 10, lengths.end())};
}

// The first thing A2C learns on the walker is to stop falling at once: the
// early episodes last about 100-200 steps, those after 200,000 steps many
// hundreds. The bound (3x) leaves room for the run's ups and downs. The
// learner pushes to the parameter server's rules in the same process
// (LocalA3c), which publishes the merged statistics' normaliser after every
// push, as the parameter server does.
TEST(A3cLearner, ShortSeededRunLearnsToStayUp) {
  config::A3cConfig c;  // the defaults, but 8 environments x 8 steps per push
  c.envs_per_learner = 8;
  // Seed 1's initial policy happens to stand still (first episodes of 337
  // steps, then it learns to fall less slowly); seeds 2-5 all go from
  // 78-123 to 1293-1600 steps (measured on Box2D 2.3).
  c.seed = 2;
  const auto [first, last] = FirstAndLastLengths(c, 3125);  // 200,000 env steps
  std::printf("episode length: first 20 %.0f, last 10 %.0f\n", first, last);
  EXPECT_GT(last, 3 * first);
}

// The same for the LSTM policy (H = 16, no history) in half the steps (it
// gets there by about 80,000; 40,000 are not enough).
TEST(A3cLearner, ShortSeededLstmRunLearnsToStayUp) {
  config::A3cConfig c;
  c.envs_per_learner = 8;
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 16;
  const auto [first, last] = FirstAndLastLengths(c, 1563);  // 100,032 env steps
  std::printf("LSTM episode length: first 20 %.0f, last 10 %.0f\n", first, last);
  EXPECT_GT(last, 3 * first);
}

}  // namespace
}  // namespace strider::worker
