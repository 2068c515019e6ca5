// The gated mixture policy (common/mixture_policy.h), its gate's fit
// (common/gate_fit.h) and `strider mix`'s builder (app/mixture_builder.h) on
// real walker episodes and the committed hardcore checkpoints: a closed gate
// is expert A bit for bit, an open one is B with its own normalisation, each
// expert keeps its own memory, copies agree bit for bit, the fit learns a
// rule it can represent and repeats itself, and the written checkpoint reads
// back as the same policy.
#include "common/mixture_policy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/mixture_builder.h"
#include "common/es_seeds.h"
#include "common/gate_fit.h"
#include "common/noise.h"
#include "common/policy_network.h"
#include "common/policy_runner.h"
#include "env/walker.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"
#include "worker/checkpoint_policy.h"

namespace strider {
namespace {

const std::string kRuns = std::string(STRIDER_SOURCE_DIR) + "/docs/results/runs/";
// A: an LSTM 32 (stage 10's); B: an MLP (stage 4's stump walker); both hardcore, hidden [40, 40].
const std::string kLstmExpert = kRuns + "es_hardcore_lstm_fine/checkpoints/best.pb";
const std::string kMlpExpert = kRuns + "es_hardcore_stumps/checkpoints/gen-000400.pb";

config::EsConfig MixtureConfig() {
  config::EsConfig c;
  c.policy = common::PolicyKind::kMixture;
  c.lstm_size = 6;
  c.gate_hidden = 5;
  c.hidden = {7};
  return c;
}

std::vector<float> Random(size_t n, uint64_t seed, float scale) {
  std::vector<float> p(n);
  common::NoiseSource(seed).Fill(0, 0, p.data(), p.size());
  for (float& v : p) v *= scale;
  return p;
}

// The gate of `m` in `params` forced shut (g = 0) or open (g = 1).
void ForceGate(const common::MixturePolicy& m, bool open, std::vector<float>& params) {
  const int n = m.shape().expert.input, h = m.shape().gate_hidden;
  const size_t out = static_cast<size_t>(m.gate_offset()) + static_cast<size_t>(h) * n + h;
  std::fill(params.begin() + static_cast<long>(out), params.end(), 0.0f);
  params.back() = open ? 20.0f : -20.0f;
}

TEST(MixturePolicy, LayoutStateAndKind) {
  const common::PolicyNetwork net(MixtureConfig());
  ASSERT_EQ(net.kind(), common::PolicyKind::kMixture);
  const common::MixturePolicy& m = *net.mixture();
  const int expert = m.expert_params();
  EXPECT_EQ(expert, 4 * 6 * (24 + 6) + 4 * 6 + (30 * 7 + 7) + (7 * 4 + 4));
  EXPECT_EQ(m.b_offset(), expert);
  EXPECT_EQ(m.gate_offset(), 2 * expert + 2 * 24);
  EXPECT_EQ(net.num_params(), 2 * expert + 48 + (24 * 5 + 5) + (5 + 1));
  EXPECT_EQ(net.state_size(), 2 * 2 * 6);
  EXPECT_EQ(common::DescribePolicy(MixtureConfig()),
            "mixture of lstm 6, gate 5, history 1, hidden [7]");
  const std::vector<float> init = net.InitParams(3);
  EXPECT_EQ(init, net.InitParams(3));
  EXPECT_NE(std::vector<float>(init.begin(), init.begin() + expert),
            std::vector<float>(init.begin() + expert, init.begin() + 2 * expert))
      << "the experts start from different keys";
  for (int i = 0; i < 24; ++i) {
    EXPECT_EQ(init[m.scale_offset() + i], 1.0f);
    EXPECT_EQ(init[m.shift_offset() + i], 0.0f);
  }
}

TEST(MixturePolicy, AShutGateIsExpertABitForBitAndEachExpertKeepsItsOwnState) {
  const common::PolicyNetwork net(MixtureConfig());
  const common::MixturePolicy& m = *net.mixture();
  std::vector<float> p = Random(static_cast<size_t>(net.num_params()), 11, 0.3f);
  for (int i = 0; i < 24; ++i) {  // B sees another input
    p[m.scale_offset() + i] = 1.5f;
    p[m.shift_offset() + i] = 0.0f;
  }
  ForceGate(m, false, p);
  std::vector<float> open = p;
  ForceGate(m, true, open);
  std::vector<float> state(static_cast<size_t>(net.state_size()), 0.0f), state_open = state;
  std::vector<float> a_state(static_cast<size_t>(m.expert().state_size()), 0.0f);
  std::vector<float> b_state = a_state;
  std::vector<float> xb(24);
  for (int t = 0; t < 20; ++t) {
    const std::vector<float> x = Random(24, 100 + t, 1.0f);
    float mix[4], a[4], b[4], mix_open[4];
    net.Step(p.data(), x.data(), state.data(), mix);
    net.Step(open.data(), x.data(), state_open.data(), mix_open);
    m.expert().Step(p.data(), x.data(), a_state.data(), a);
    for (int i = 0; i < 24; ++i) xb[i] = std::clamp(x[i] * 1.5f, -5.0f, 5.0f);
    m.expert().Step(p.data() + m.b_offset(), xb.data(), b_state.data(), b);
    EXPECT_EQ(std::memcmp(mix, a, sizeof(a)), 0) << "step " << t;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(mix_open[k], b[k], 1e-6f) << "step " << t;
    // The state is [A's | B's], each as its expert alone made it, open or shut.
    EXPECT_EQ(std::memcmp(state.data(), a_state.data(), a_state.size() * 4), 0);
    EXPECT_EQ(std::memcmp(state.data() + a_state.size(), b_state.data(), b_state.size() * 4), 0);
    EXPECT_EQ(state, state_open);
  }
}

TEST(MixturePolicy, ShiftedCopiesAndSeparateObjectsGiveTheSameBits) {
  const common::PolicyNetwork one(MixtureConfig()), two(MixtureConfig());
  const std::vector<float> p = Random(static_cast<size_t>(one.num_params()), 5, 0.4f);
  std::vector<float> shifted(p.size() + 1);
  std::copy(p.begin(), p.end(), shifted.begin() + 1);
  std::vector<float> s1(static_cast<size_t>(one.state_size())), s2 = s1;
  for (int t = 0; t < 30; ++t) {
    const std::vector<float> x = Random(24, 200 + t, 2.0f);
    float a1[4], a2[4];
    one.Step(p.data(), x.data(), s1.data(), a1);
    two.Step(shifted.data() + 1, x.data(), s2.data(), a2);
    ASSERT_EQ(std::memcmp(a1, a2, sizeof(a1)), 0) << "step " << t;
  }
}

TEST(MixtureConfig, RoundTripsThroughTheWireAndToml) {
  config::EsConfig c = MixtureConfig();
  c.hardcore = true;
  wire::EsConfigMsg m;
  proto::ToWire(c, &m);
  EXPECT_EQ(m.gate_hidden(), 5u);
  auto back = proto::FromWire(m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(proto::SameConfig(*back, c));
  EXPECT_EQ(back->gate_hidden, 5);
  // A mixture without its gate's size is refused; another kind's bytes have none.
  m.set_gate_hidden(0);
  EXPECT_FALSE(proto::FromWire(m).ok());
  config::EsConfig mlp;
  mlp.gate_hidden = 9;
  proto::ToWire(mlp, &m);
  EXPECT_EQ(m.gate_hidden(), 0u);
  auto toml = run::ParseConfig<config::EsConfig>(run::ConfigToToml(c), "mixture.toml", {});
  ASSERT_TRUE(toml.ok()) << toml.status().message();
  EXPECT_TRUE(proto::SameConfig(*toml, c));
  auto bad =
      run::ParseConfig<config::EsConfig>("policy = \"mixture\"\ngate_hidden = 0\n", "bad.toml", {});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("gate_hidden must be in [1, 1024]"), std::string::npos);
  // A3C trains a mixture too (tests/common/mixture_actor_critic_test.cc).
  config::A3cConfig a3c;
  a3c.policy = common::PolicyKind::kMixture;
  EXPECT_OK(config::ValidateA3cConfig(a3c));
}

TEST(GateFit, LearnsARuleItCanRepresentAndRepeatsItself) {
  const common::Mlp gate(common::MlpShape{.input = 24, .hidden = {8}, .output = 1});
  std::vector<float> inputs = Random(24 * 4000, 9, 1.0f);
  std::vector<uint8_t> labels;
  for (size_t k = 0; k < 4000; ++k)
    labels.push_back(inputs[k * 24 + 3] - inputs[k * 24 + 17] > 0.2f);
  std::vector<float> p = gate.InitParams(4), q = p;
  const double before = common::GateAccuracy(gate, inputs, labels, p);
  const common::GateFitResult r = common::FitGate(gate, inputs, labels, {.epochs = 20}, p);
  EXPECT_GT(r.accuracy, 0.97) << "before the fit: " << before;
  EXPECT_LT(r.loss, 0.15);
  EXPECT_NEAR(common::GateAccuracy(gate, inputs, labels, p), r.accuracy, 0.01);
  common::FitGate(gate, inputs, labels, {.epochs = 20}, q);
  EXPECT_EQ(p, q);
}

TEST(MixExperts, AShutGateEvaluatesExactlyAsExpertAAndTheCheckpointReadsBack) {
  auto a = worker::LoadCheckpointPolicy(kLstmExpert);
  auto b = worker::LoadCheckpointPolicy(kMlpExpert);
  ASSERT_OK(a);
  ASSERT_OK(b);
  auto mix = app::MixExperts(*a, *b, 16, 1);
  ASSERT_TRUE(mix.ok()) << mix.status().message();
  EXPECT_EQ(mix->config.policy, common::PolicyKind::kMixture);
  EXPECT_EQ(mix->normalizer.mean(), a->normalizer.mean());
  const common::PolicyNetwork net(mix->config);
  ForceGate(*net.mixture(), false, mix->params);
  const std::vector<uint64_t> seeds = {common::ValidationEnvSeed(1), common::ValidationEnvSeed(2)};
  const auto mixed = worker::RunPolicyOutcomes(*mix, seeds, 2, {});
  const auto alone = worker::RunPolicyOutcomes(*a, seeds, 2, {});
  for (size_t k = 0; k < seeds.size(); ++k) {
    EXPECT_EQ(mixed[k].ret, alone[k].ret);
    EXPECT_EQ(mixed[k].steps, alone[k].steps);
  }
  const std::string dir = testing::FreshDir("mixture-checkpoint");
  ASSERT_OK(app::WriteMixtureCheckpoint(*mix, dir + "/mix.pb"));
  auto back = worker::LoadCheckpointPolicy(dir + "/mix.pb");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->params, mix->params);
  EXPECT_EQ(back->normalizer.std(), mix->normalizer.std());
  EXPECT_TRUE(proto::SameConfig(back->config, mix->config));

  // Experts of different networks are refused, naming both.
  b->config.hidden = {20};
  auto bad = app::MixExperts(*a, *b, 16, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("hidden [20]"), std::string::npos);
  // A mixture's experts are tanh networks on the normalised input.
  b->config.hidden = a->config.hidden;
  b->config.activation = common::Activation::kLeakyRelu;
  bad = app::MixExperts(*a, *b, 16, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("activation leaky_relu"), std::string::npos)
      << bad.status().message();
}

// The committed experts, read, and their mixture with a fresh gate.
class CommittedExperts : public ::testing::Test {
 protected:
  void SetUp() override {
    auto la = worker::LoadCheckpointPolicy(kLstmExpert);
    auto lb = worker::LoadCheckpointPolicy(kMlpExpert);
    ASSERT_OK(la);
    ASSERT_OK(lb);
    a = std::move(*la);
    b = std::move(*lb);
    auto m = app::MixExperts(a, b, 16, 1);
    ASSERT_TRUE(m.ok()) << m.status().message();
    mix = std::move(*m);
  }
  worker::CheckpointPolicy a, b, mix;
};

TEST_F(CommittedExperts, AnOpenGateActsAsExpertBWithItsOwnNormalisation) {
  const common::PolicyNetwork net(mix.config);
  ForceGate(*net.mixture(), true, mix.params);
  // Step both on the same observations (B's actions drive the walker).
  common::PolicyRunner mixed(mix.config), alone(b.config);
  env::BipedalWalker walker(env::WalkerOptions{.hardcore = true});
  env::Observation obs = walker.Reset(common::ValidationEnvSeed(3));
  auto am = mixed.Reset(mix.params.data(), mix.normalizer, obs.data());
  auto ab = alone.Reset(b.params.data(), b.normalizer, obs.data());
  int compared = 0;
  for (int t = 0; t < 300; ++t) {
    // Where A's normaliser clips an input at +-5, B's transform of it cannot
    // be B's own (the docs say so); B as lifted has no memory, so the other
    // steps still compare.
    std::vector<float> na(24);
    mix.normalizer.Apply(obs.data(), na.data());
    const bool clipped =
        std::any_of(na.begin(), na.end(), [](float v) { return std::fabs(v) >= 5.0f; });
    compared += !clipped;
    for (int k = 0; k < 4 && !clipped; ++k) ASSERT_NEAR(am[k], ab[k], 1e-5f) << "step " << t;
    auto r = walker.Step(env::Action{ab[0], ab[1], ab[2], ab[3]});
    if (r->terminated || r->truncated) break;
    obs = r->obs;
    am = mixed.Act(r->obs.data());
    ab = alone.Act(r->obs.data());
  }
  EXPECT_GT(compared, 200);
}

TEST_F(CommittedExperts, TheOracleAgreesWithItsLabelsAndTheDataIsTheSameOnAnyThreads) {
  const std::vector<uint64_t> seeds = {11, 12, 13};
  const app::GateLabel label;
  const app::GateRollouts one = app::RollOutGate(mix, seeds, true, label, 1, {});
  const app::GateRollouts two = app::RollOutGate(mix, seeds, true, label, 2, {});
  EXPECT_EQ(one.gate_agreement, 1.0);
  EXPECT_EQ(one.inputs, two.inputs);
  EXPECT_EQ(one.labels, two.labels);
  EXPECT_EQ(one.returns, two.returns);
  ASSERT_EQ(one.inputs.size(), one.labels.size() * 24);
  size_t on = 0;
  for (uint8_t l : one.labels) on += l;
  EXPECT_GT(on, 0u) << "hardcore courses hold stumps: some steps are near one";
  EXPECT_LT(on, one.labels.size());
}

TEST(FeatureNear, CountsAnyOverlapOfTheWindow) {
  const std::vector<env::CourseObstacle> course = {{env::CourseFeature::kStump, 10, 11},
                                                   {env::CourseFeature::kPit, 20, 22}};
  EXPECT_TRUE(env::FeatureNear(course, env::CourseFeature::kStump, 8, 1, 2));  // ahead
  EXPECT_FALSE(env::FeatureNear(course, env::CourseFeature::kStump, 7.9, 1, 2));
  EXPECT_TRUE(env::FeatureNear(course, env::CourseFeature::kStump, 12, 1, 2));  // behind
  EXPECT_FALSE(env::FeatureNear(course, env::CourseFeature::kStump, 12.1, 1, 2));
  EXPECT_FALSE(env::FeatureNear(course, env::CourseFeature::kStump, 21, 1, 2));  // a pit there
  app::GateLabel label{.except = env::CourseFeature::kPit};
  label.ahead = 10;
  EXPECT_TRUE(app::WantExpertB(course, label, 5));
  EXPECT_FALSE(app::WantExpertB(course, label, 11)) << "a pit in the window too";
}

}  // namespace
}  // namespace strider
