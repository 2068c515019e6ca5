// The actor-critic's hand-written gradient against central finite
// differences, block by block: policy weights and biases of every layer, the
// log standard deviations, the value network's weights and biases, for each
// pair of units (tanh or leaky ReLU hidden layers; a tanh, softsign or
// linear mean); and the squashed mean network against common::Mlp.
#include "common/actor_critic.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/mlp.h"
#include "common/noise.h"
#include "tests/support/finite_difference.h"

namespace strider::common {
namespace {

ActorCriticShape SmallShape() {
  ActorCriticShape s;
  s.obs_dim = 5;
  s.action_dim = 3;
  s.policy_hidden = {7, 6};
  s.value_hidden = {4};
  return s;
}

ActorCriticBatch RandomBatch(const ActorCriticShape& s, int t, uint64_t seed) {
  const NoiseSource noise(seed);
  auto fill = [&](Eigen::MatrixXd& m, int rows, int cols, uint64_t index, double scale) {
    std::vector<float> v(static_cast<size_t>(rows * cols));
    noise.Fill(1, index, v.data(), v.size());
    m.resize(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m(r, c) = scale * v[static_cast<size_t>(r * cols + c)];
  };
  ActorCriticBatch b;
  Eigen::MatrixXd adv, ret;
  fill(b.obs, t, s.obs_dim, 0, 1.0);
  fill(b.actions, t, s.action_dim, 1, 0.8);
  fill(adv, t, 1, 2, 2.0);
  fill(ret, t, 1, 3, 3.0);
  b.advantages = adv.col(0);
  b.returns = ret.col(0);
  return b;
}

std::vector<double> ToDouble(const std::vector<float>& p) { return {p.begin(), p.end()}; }

TEST(ActorCritic, ParameterCountAndLayout) {
  const ActorCritic ac(SmallShape());
  const int policy = (7 * 5 + 7) + (6 * 7 + 6) + (3 * 6 + 3);
  const int value = (4 * 5 + 4) + (1 * 4 + 1);
  EXPECT_EQ(ac.policy_params(), policy);
  EXPECT_EQ(ac.value_offset(), policy + 3);
  EXPECT_EQ(ac.num_params(), policy + 3 + value);
  const auto p = ac.InitParams(1);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(p[static_cast<size_t>(policy + k)], -0.5f);
}

// The hidden layers' unit and the mean's output unit of one case.
struct Units {
  Unit hidden, mean;
  const char* name;
};

// SmallShape() with the units of `u`.
ActorCriticShape SmallShape(const Units& u) {
  ActorCriticShape s = SmallShape();
  s.hidden_unit = u.hidden;
  s.mean_unit = u.mean;
  return s;
}

std::string NameOf(const ::testing::TestParamInfo<Units>& kind) { return kind.param.name; }

class ActorCriticGradient : public ::testing::TestWithParam<Units> {};

// With and without a squashing of the mean's output layer, and with each unit.
TEST_P(ActorCriticGradient, MatchesFiniteDifferencesForEveryBlock) {
  const ActorCritic ac(SmallShape(GetParam()));
  std::vector<double> p = ToDouble(ac.InitParams(3));
  // Move the policy's output layer and log-stds off their special start.
  for (int k = 0; k < ac.policy_params(); ++k) p[static_cast<size_t>(k)] *= 1.0 + 0.1 * (k % 5);
  for (int k = 0; k < 3; ++k) p[static_cast<size_t>(ac.policy_params() + k)] = -0.3 + 0.2 * k;
  const ActorCriticBatch batch = RandomBatch(ac.shape(), 9, 5);
  const ActorCriticLossOptions o{.value_coeff = 0.4, .entropy_coeff = 0.01};
  std::vector<double> grad;
  ac.LossAndGradient(p, batch, o, &grad);

  // Blocks: [begin, end) of the parameter vector, each checked in full.
  const int w1 = 7 * 5, b1 = w1 + 7, w2 = b1 + 6 * 7, b2 = w2 + 6, w3 = b2 + 3 * 6, b3 = w3 + 3;
  const int ls = ac.policy_params(), vo = ac.value_offset();
  const struct {
    const char* name;
    int begin, end;
  } blocks[] = {
      {"policy W1", 0, w1},           {"policy b1", w1, b1},         {"policy W2", b1, w2},
      {"policy b2", w2, b2},          {"policy W3", b2, w3},         {"policy b3", w3, b3},
      {"log_std", ls, ls + 3},        {"value W1", vo, vo + 20},     {"value b1", vo + 20, vo + 24},
      {"value W2", vo + 24, vo + 28}, {"value b2", vo + 28, vo + 29}};
  ASSERT_EQ(b3, ls);
  ASSERT_EQ(vo + 29, ac.num_params());
  auto objective = [&](const std::vector<double>& q) {
    std::vector<double> unused;
    return ac.LossAndGradient(q, batch, o, &unused).total;
  };
  for (const auto& blk : blocks) {
    const testing::BlockError e =
        testing::CompareWithFiniteDifferences(p, grad, blk.begin, blk.end, objective);
    EXPECT_LT(e.worst, 1e-6) << blk.name << " (largest entry " << e.scale << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Units, ActorCriticGradient,
    ::testing::Values(Units{Unit::kTanh, Unit::kTanh, "TanhMean"},
                      Units{Unit::kTanh, Unit::kLinear, "LinearMean"},
                      Units{Unit::kLeakyRelu, Unit::kSoftsign, "LeakyReluSoftsignMean"},
                      Units{Unit::kLeakyRelu, Unit::kTanh, "LeakyReluTanhMean"}),
    NameOf);

class ActorCriticMean : public ::testing::TestWithParam<Units> {};

// The squashed mean network is common::Mlp of the same units: same layout,
// same function (to rounding: Mlp computes in float with DetTanh).
TEST_P(ActorCriticMean, SquashedMeanIsTheEsPolicyNetwork) {
  const ActorCriticShape s = SmallShape(GetParam());
  const ActorCritic ac(s);
  std::vector<float> pf = ac.InitParams(11);
  for (size_t k = 0; k < pf.size(); ++k) pf[k] *= 1.0f + 0.05f * static_cast<float>(k % 7);
  const Mlp mlp(MlpShape{.input = s.obs_dim,
                         .hidden = s.policy_hidden,
                         .output = s.action_dim,
                         .hidden_unit = s.hidden_unit,
                         .output_unit = s.mean_unit});
  ASSERT_EQ(mlp.num_params(), ac.policy_params());
  const ActorCriticBatch b = RandomBatch(s, 6, 4);
  Eigen::MatrixXd mean;
  ac.Forward(ToDouble(pf), b.obs, &mean, nullptr);
  for (int t = 0; t < 6; ++t) {
    std::vector<float> in(static_cast<size_t>(s.obs_dim)), out(static_cast<size_t>(s.action_dim));
    for (int k = 0; k < s.obs_dim; ++k)
      in[static_cast<size_t>(k)] = static_cast<float>(b.obs(t, k));
    mlp.Forward(pf.data(), in.data(), out.data());
    for (int k = 0; k < s.action_dim; ++k)
      EXPECT_NEAR(out[static_cast<size_t>(k)], mean(t, k), 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Units, ActorCriticMean,
                         ::testing::Values(Units{Unit::kTanh, Unit::kTanh, "Tanh"},
                                           Units{Unit::kLeakyRelu, Unit::kSoftsign,
                                                 "LeakyReluSoftsign"}),
                         NameOf);

TEST(ActorCritic, LogProbIsTheGaussianDensity) {
  ActorCriticShape s = SmallShape();
  const ActorCritic ac(s);
  const std::vector<double> p = ToDouble(ac.InitParams(7));
  const ActorCriticBatch b = RandomBatch(s, 4, 9);
  Eigen::MatrixXd mean;
  ac.Forward(p, b.obs, &mean, nullptr);
  const Eigen::VectorXd lp = ac.LogProb(p, b.obs, b.actions);
  for (int t = 0; t < 4; ++t) {
    double want = 0;
    for (int k = 0; k < 3; ++k) {
      const double sd = std::exp(-0.5);
      const double z = (b.actions(t, k) - mean(t, k)) / sd;
      want += -0.5 * z * z - std::log(sd) - 0.5 * std::log(2 * M_PI);
    }
    EXPECT_NEAR(lp(t), want, 1e-12);
  }
}

TEST(ActorCritic, InitialPolicyMeanIsNearZero) {
  const ActorCritic ac(ActorCriticShape{});
  const std::vector<double> p = ToDouble(ac.InitParams(1));
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(16, 24) * 3.0;
  Eigen::MatrixXd mean;
  ac.Forward(p, obs, &mean, nullptr);
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace strider::common
