// The network keys both algorithms' configs share (conv, conv_kernels,
// activation, mean_output, obs_transform): read from TOML by the same names,
// saved and read back, carried on the wire (the defaults unset, so older
// configs keep their bytes), refused with what is allowed, named by
// DescribePolicy, and configs/a3c_hardcore_conv.toml as the source's
// architecture within the size limits.
#include <gtest/gtest.h>

#include "common/policy_network.h"
#include "config/a3c_shape.h"
#include "config/size_limits.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "tests/support/status_matchers.h"
#include "tests/support/wire_round_trip.h"

namespace strider::run {
namespace {

using common::Activation;
using common::MeanOutput;
using common::ObsTransform;
using common::PolicyKind;

constexpr const char* kKeys =
    "policy = \"lstm\"\nhistory = 2\nconv = [8, 4]\nconv_kernels = [3, 2]\n"
    "activation = \"leaky_relu\"\nmean_output = \"softsign\"\nobs_transform = \"clip_scale\"\n";

template <typename C>
void ExpectTheKeys(const C& c) {
  EXPECT_EQ(c.conv, (std::vector<int>{8, 4}));
  EXPECT_EQ(c.conv_kernels, (std::vector<int>{3, 2}));
  EXPECT_EQ(c.activation, Activation::kLeakyRelu);
  EXPECT_EQ(c.mean_output, MeanOutput::kSoftsign);
  EXPECT_EQ(c.obs_transform, ObsTransform::kClipScale);
}

TEST(NetworkKeys, BothAlgorithmsReadThemByTheSameNames) {
  const auto es = ParseConfig<config::EsConfig>(kKeys, "es.toml", {});
  ASSERT_TRUE(es.ok()) << es.status().message();
  ExpectTheKeys(*es);
  const auto a3c = ParseConfig<config::A3cConfig>(kKeys, "a3c.toml", {});
  ASSERT_TRUE(a3c.ok()) << a3c.status().message();
  ExpectTheKeys(*a3c);
  // A3C's noise-free policy is the ES network of the same keys.
  config::EsConfig same = *es;
  same.hidden = a3c->hidden;
  EXPECT_TRUE(proto::SameConfig(config::PolicyConfigOf(*a3c), same));
}

TEST(NetworkKeys, SavedFilesAndWireMessagesReadBackTheSame) {
  const auto es = ParseConfig<config::EsConfig>(kKeys, "es.toml", {});
  const auto a3c = ParseConfig<config::A3cConfig>(kKeys, "a3c.toml", {});
  ASSERT_OK(es);
  ASSERT_OK(a3c);
  const auto es_back = ParseConfig<config::EsConfig>(ConfigToToml(*es), "saved.toml", {});
  ASSERT_TRUE(es_back.ok()) << es_back.status().message();
  ExpectTheKeys(*es_back);
  EXPECT_TRUE(proto::SameConfig(*es_back, *es));
  const auto a3c_back = ParseConfig<config::A3cConfig>(ConfigToToml(*a3c), "saved.toml", {});
  ASSERT_TRUE(a3c_back.ok()) << a3c_back.status().message();
  ExpectTheKeys(*a3c_back);
  EXPECT_TRUE(proto::SameConfig(*a3c_back, *a3c));

  wire::EsConfigMsg em;
  const auto es_wire = testing::ThroughTheWire(*es, &em);
  EXPECT_EQ(em.activation(), wire::ACTIVATION_LEAKY_RELU);
  ASSERT_TRUE(es_wire.ok()) << es_wire.status().message();
  ExpectTheKeys(*es_wire);
  wire::A3cConfigMsg am;
  const auto a3c_wire = testing::ThroughTheWire(*a3c, &am);
  EXPECT_EQ(am.obs_transform(), wire::OBS_TRANSFORM_CLIP_SCALE);
  ASSERT_TRUE(a3c_wire.ok()) << a3c_wire.status().message();
  ExpectTheKeys(*a3c_wire);
}

// At their defaults the keys are neither in the saved file nor on the wire:
// a config without them has the text and the bytes it had before they existed.
TEST(NetworkKeys, DefaultsLeaveTheSavedFileAndTheWireBytesAsBefore) {
  for (const std::string& text :
       {ConfigToToml(config::EsConfig{}), ConfigToToml(config::A3cConfig{})}) {
    for (const char* key : {"conv", "activation", "mean_output", "obs_transform"})
      EXPECT_EQ(text.find(key), std::string::npos) << key;
  }
  wire::EsConfigMsg em;
  proto::ToWire(config::EsConfig{}, &em);
  wire::EsConfigMsg em_old = em;  // what a build without the fields wrote
  em_old.clear_conv();
  em_old.clear_conv_kernels();
  em_old.clear_activation();
  em_old.clear_mean_output();
  em_old.clear_obs_transform();
  EXPECT_EQ(em.SerializeAsString(), em_old.SerializeAsString());
  wire::A3cConfigMsg am;
  proto::ToWire(config::A3cConfig{}, &am);
  wire::A3cConfigMsg am_old = am;
  am_old.clear_conv();
  am_old.clear_conv_kernels();
  am_old.clear_activation();
  am_old.clear_mean_output();
  am_old.clear_obs_transform();
  EXPECT_EQ(am.SerializeAsString(), am_old.SerializeAsString());
  const auto back = proto::FromWire(am_old);
  ASSERT_OK(back);
  EXPECT_TRUE(back->conv.empty());
  EXPECT_EQ(back->activation, Activation::kTanh);
  EXPECT_EQ(back->mean_output, MeanOutput::kTanh);
  EXPECT_EQ(back->obs_transform, ObsTransform::kNormalize);
}

TEST(NetworkKeys, BadValuesAreErrorsThatSayWhatIsAllowed) {
  const struct {
    const char* text;
    const char* says;
  } cases[] = {
      {"activation = \"relu\"\n", "activation must be \"tanh\" or \"leaky_relu\""},
      {"mean_output = \"sigmoid\"\n", "mean_output must be \"tanh\" or \"softsign\""},
      {"obs_transform = \"whiten\"\n", "obs_transform must be \"normalize\" or \"clip_scale\""},
      {"policy = \"lstm\"\nconv = [32]\n",
       "conv_kernels must give one kernel width per conv layer (conv has 1, conv_kernels 0)"},
      {"conv = [32]\nconv_kernels = [3]\n", "conv needs policy = \"lstm\""},
      {"policy = \"lstm\"\nconv = [2000]\nconv_kernels = [3]\n",
       "sizes must be integers in [1, 1024]"},
      {"policy = \"lstm\"\nconv = [8]\nconv_kernels = [25]\n", "sizes must be integers in [1, 24]"},
      {"policy = \"lstm\"\nconv = [1, 1, 1, 1, 1, 1, 1, 1, 1]\n",
       "conv must be a list of at most 8"},
      {"conv = 32\n", "conv must be a list of at most 8 sizes"},
  };
  for (const auto& c : cases) {
    for (const Status& s : {ParseConfig<config::EsConfig>(c.text, "es.toml", {}).status(),
                            ParseConfig<config::A3cConfig>(c.text, "a3c.toml", {}).status()}) {
      ASSERT_FALSE(s.ok()) << c.text;
      EXPECT_NE(s.message().find(c.says), std::string::npos) << s.message();
    }
  }
  // A mixture (ES only) keeps its tanh networks on the normalised input.
  const auto mixture =
      ParseConfig<config::EsConfig>("policy = \"mixture\"\nactivation = \"leaky_relu\"\n", "m", {});
  ASSERT_FALSE(mixture.ok());
  EXPECT_NE(mixture.status().message().find("for policy = \"mlp\" or \"lstm\""), std::string::npos)
      << mixture.status().message();
}

TEST(NetworkKeys, AnUnknownWireValueIsRefusedAsFromANewerStrider) {
  wire::A3cConfigMsg m;
  proto::ToWire(config::A3cConfig{}, &m);
  m.set_activation(static_cast<wire::Activation>(7));
  auto c = proto::FromWire(m);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("activation 7 is unknown"), std::string::npos)
      << c.status().message();
  EXPECT_NE(c.status().message().find("newer strider"), std::string::npos);
  wire::EsConfigMsg e;
  proto::ToWire(config::EsConfig{}, &e);
  e.set_obs_transform(static_cast<wire::ObsTransform>(3));
  EXPECT_FALSE(proto::FromWire(e).ok());
  proto::ToWire(config::EsConfig{}, &e);
  e.set_policy(wire::POLICY_LSTM);
  for (int k = 0; k < 9; ++k) {
    e.add_conv(4);
    e.add_conv_kernels(3);
  }
  EXPECT_FALSE(proto::FromWire(e).ok());
}

TEST(NetworkKeys, DescribePolicyNamesEveryKeyThatIsNotTheDefault) {
  const auto es = ParseConfig<config::EsConfig>(kKeys, "es.toml", {});
  ASSERT_OK(es);
  EXPECT_EQ(common::DescribePolicy(*es),
            "lstm 32, conv [8, 4] kernels [3, 2], history 2, hidden [40, 40], activation "
            "leaky_relu, mean_output softsign, obs_transform clip_scale");
  EXPECT_EQ(common::DescribePolicy(config::EsConfig{}), "mlp, history 1, hidden [40, 40]");
}

// The shipped config is dgriff777/a3c_continuous's A3C_CONV: 4 frames, the
// convolutions to 1600 features, an LSTM of 128 (about 885k weights), a
// softsign mean; it fits the message and checkpoint limits with room.
TEST(NetworkKeys, TheHardcoreConvConfigIsTheSourcesArchitecture) {
  const auto c = LoadConfigFile<config::A3cConfig>(
      std::string(STRIDER_SOURCE_DIR) + "/configs/a3c_hardcore_conv.toml", config::A3cConfig{});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(c->hardcore);
  EXPECT_EQ(c->history, 4);
  EXPECT_EQ(c->policy, PolicyKind::kLstm);
  EXPECT_EQ(c->lstm_size, 128);
  EXPECT_EQ(c->conv, (std::vector<int>{32, 32, 64, 64}));
  EXPECT_EQ(c->conv_kernels, (std::vector<int>{3, 3, 2, 1}));
  EXPECT_EQ(c->activation, Activation::kLeakyRelu);
  EXPECT_EQ(c->mean_output, MeanOutput::kSoftsign);
  EXPECT_EQ(c->obs_transform, ObsTransform::kClipScale);
  const common::ActorCriticShape shape = config::A3cShape(*c);
  EXPECT_EQ(shape.conv.output_size(), 1600);
  const common::ActorCritic ac(shape);
  const int cell = 4 * 128 * (1600 + 128 + 1);
  EXPECT_EQ(cell, 885248);
  EXPECT_GT(ac.num_params(), 11840 + cell);
  const config::RunSizes sizes = config::A3cRunSizes(*c);
  EXPECT_EQ(sizes.params, ac.num_params());
  EXPECT_LT(sizes.message_bytes, config::kMaxBodyBytes / 8);
  EXPECT_LT(sizes.checkpoint_bytes, config::kMaxCheckpointBytes / 8);
  // Its noise-free policy is an ES policy, as valid for ES as for A3C.
  const config::EsConfig policy = config::PolicyConfigOf(*c);
  EXPECT_TRUE(config::ValidateEsConfig(policy).ok()) << config::ValidateEsConfig(policy).message();
  EXPECT_EQ(common::PolicyNumParams(policy), ac.policy_params());
}

}  // namespace
}  // namespace strider::run
