// The A3C configuration's memory keys (history, policy, lstm_size, and a
// mixture's gate_hidden): read from TOML, saved and read back, refused out of
// range, and on the wire, where the defaults stay unset so that a config
// without memory keeps its old bytes.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/policy_network.h"
#include "config/a3c_shape.h"
#include "proto/convert.h"
#include "run/config_file.h"
#include "tests/support/status_matchers.h"

namespace strider::run {
namespace {

using common::PolicyKind;
using config::A3cConfig;

TEST(A3cConfigFile, ReadsTheMemoryKeys) {
  const auto c = ParseConfig<config::A3cConfig>("history = 3\npolicy = \"lstm\"\nlstm_size = 16\n",
                                                "m.toml", {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->history, 3);
  EXPECT_EQ(c->policy, PolicyKind::kLstm);
  EXPECT_EQ(c->lstm_size, 16);
  const auto d = ParseConfig<config::A3cConfig>("", "empty.toml", {});
  ASSERT_OK(d);
  EXPECT_EQ(d->history, 1);
  EXPECT_EQ(d->policy, PolicyKind::kMlp);
  EXPECT_EQ(d->lstm_size, 32);
}

TEST(A3cConfigFile, SavedConfigReadsBackTheSame) {
  A3cConfig c;
  c.history = 4;
  c.policy = PolicyKind::kLstm;
  c.lstm_size = 7;
  c.hidden = {8};
  c.value_warmup_steps = 5000;
  const auto back = ParseConfig<config::A3cConfig>(ConfigToToml(c), "saved.toml", {});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(proto::SameConfig(c, *back));
  EXPECT_EQ(back->value_warmup_steps, 5000u);
  EXPECT_EQ(ConfigToToml(A3cConfig{}).find("value_warmup_steps"), std::string::npos);
  const auto beyond =
      ParseConfig<config::A3cConfig>("total_steps = 100\nvalue_warmup_steps = 101\n", "w.toml", {});
  ASSERT_FALSE(beyond.ok());
  EXPECT_NE(beyond.status().message().find("value_warmup_steps must be at most total_steps"),
            std::string::npos)
      << beyond.status().message();
  EXPECT_EQ(back->policy, PolicyKind::kLstm);
  EXPECT_EQ(back->lstm_size, 7);
  EXPECT_EQ(back->history, 4);
}

TEST(A3cConfigFile, BadMemoryValuesAreErrorsThatSayWhatIsAllowed) {
  const auto policy = ParseConfig<config::A3cConfig>("policy = \"gru\"\n", "p.toml", {});
  ASSERT_FALSE(policy.ok());
  EXPECT_NE(policy.status().message().find("policy must be \"mlp\", \"lstm\" or \"mixture\""),
            std::string::npos)
      << policy.status().message();
  const auto history = ParseConfig<config::A3cConfig>("history = 65\n", "h.toml", {});
  ASSERT_FALSE(history.ok());
  EXPECT_NE(history.status().message().find("history must be in [1, 64]"), std::string::npos);
  const auto size = ParseConfig<config::A3cConfig>("lstm_size = 0\n", "s.toml", {});
  ASSERT_FALSE(size.ok());
  EXPECT_NE(size.status().message().find("lstm_size must be in [1, 1024]"), std::string::npos);
}

// A config without memory serialises as before these fields existed (no
// field 26..28), so old checkpoints, peers and hashes are unchanged; 0 reads
// as the default.
TEST(A3cConfigWire, DefaultsStayUnsetAndRoundTrip) {
  wire::A3cConfigMsg m;
  proto::ToWire(A3cConfig{}, &m);
  EXPECT_EQ(m.history(), 0u);
  EXPECT_EQ(m.policy(), wire::POLICY_MLP);
  EXPECT_EQ(m.lstm_size(), 0u);
  wire::A3cConfigMsg old = m;  // what a build without the fields wrote
  old.clear_history();
  old.clear_policy();
  old.clear_lstm_size();
  EXPECT_EQ(m.SerializeAsString(), old.SerializeAsString());
  auto back = proto::FromWire(old);
  ASSERT_OK(back);
  EXPECT_TRUE(proto::SameConfig(*back, A3cConfig{}));

  A3cConfig lstm;
  lstm.history = 2;
  lstm.policy = PolicyKind::kLstm;
  lstm.lstm_size = 48;
  proto::ToWire(lstm, &m);
  EXPECT_EQ(m.policy(), wire::POLICY_LSTM);
  back = proto::FromWire(m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->history, 2);
  EXPECT_EQ(back->policy, PolicyKind::kLstm);
  EXPECT_EQ(back->lstm_size, 48);
}

TEST(A3cConfigWire, AnUnknownPolicyOrABadSizeIsRefused) {
  wire::A3cConfigMsg m;
  proto::ToWire(A3cConfig{}, &m);
  m.set_policy(static_cast<wire::PolicyKind>(7));
  auto c = proto::FromWire(m);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("policy 7"), std::string::npos) << c.status().message();
  m.set_policy(wire::POLICY_MIXTURE);  // without its gate's size
  c = proto::FromWire(m);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("gate_hidden must be in [1, 1024]"), std::string::npos)
      << c.status().message();
  m.set_policy(wire::POLICY_LSTM);
  m.set_lstm_size(5000);
  EXPECT_FALSE(proto::FromWire(m).ok());
  m.set_lstm_size(0);
  m.set_history(1u << 31);
  EXPECT_FALSE(proto::FromWire(m).ok());
}

// A mixture: gate_hidden in its saved TOML and on the wire, and in no other
// kind's (their files and bytes stay as they were); it takes no convolutions
// and no other units, each refusal saying so.
TEST(A3cConfigMixture, RoundTripsAndRefusesWhatItCannotBe) {
  const auto c = ParseConfig<config::A3cConfig>(
      "policy = \"mixture\"\nlstm_size = 6\nhidden = [7]\ngate_hidden = 5\nhistory = 2\n", "m.toml",
      {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->policy, PolicyKind::kMixture);
  EXPECT_EQ(c->gate_hidden, 5);
  const std::string toml = ConfigToToml(*c);
  EXPECT_NE(toml.find("gate_hidden = 5\n"), std::string::npos) << toml;
  EXPECT_EQ(ConfigToToml(A3cConfig{}).find("gate_hidden"), std::string::npos);
  const auto back = ParseConfig<config::A3cConfig>(toml, "saved.toml", {});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(proto::SameConfig(*c, *back));

  wire::A3cConfigMsg m;
  proto::ToWire(*c, &m);
  EXPECT_EQ(m.policy(), wire::POLICY_MIXTURE);
  EXPECT_EQ(m.gate_hidden(), 5u);
  auto wire_back = proto::FromWire(m);
  ASSERT_TRUE(wire_back.ok()) << wire_back.status().message();
  EXPECT_EQ(wire_back->gate_hidden, 5);
  EXPECT_TRUE(proto::SameConfig(*c, *wire_back));
  A3cConfig lstm = *c;
  lstm.policy = PolicyKind::kLstm;
  proto::ToWire(lstm, &m);
  EXPECT_EQ(m.gate_hidden(), 0u);

  EXPECT_EQ(config::A3cShape(*c).gate_hidden, 5);
  EXPECT_EQ(config::A3cShape(*c).lstm_size, 6);
  EXPECT_EQ(config::A3cShape(lstm).gate_hidden, 0);
  EXPECT_EQ(common::DescribePolicy(config::PolicyConfigOf(*c)),
            "mixture of lstm 6, gate 5, history 2, hidden [7]");

  for (const auto& [extra, says] : std::vector<std::pair<std::string, std::string>>{
           {"conv = [3]\nconv_kernels = [3]\n", "conv needs policy = \"lstm\""},
           {"activation = \"leaky_relu\"\n", "a mixture's experts and gate are tanh networks"},
           {"gate_hidden = 0\n", "gate_hidden must be in [1, 1024]"}}) {
    const auto bad =
        ParseConfig<config::A3cConfig>("policy = \"mixture\"\n" + extra, "bad.toml", {});
    ASSERT_FALSE(bad.ok()) << extra;
    EXPECT_NE(bad.status().message().find(says), std::string::npos) << bad.status().message();
  }
}

// The network a memory config describes: input 24 * history, an LSTM of
// lstm_size only for policy = lstm.
TEST(A3cConfigShape, HistoryAndPolicyShapeTheNetwork) {
  A3cConfig c;
  c.history = 3;
  EXPECT_EQ(config::A3cShape(c).obs_dim, 72);
  EXPECT_EQ(config::A3cShape(c).lstm_size, 0);
  c.policy = PolicyKind::kLstm;
  c.lstm_size = 5;
  EXPECT_EQ(config::A3cShape(c).lstm_size, 5);
  EXPECT_EQ(config::PolicyConfigOf(c).history, 3);
}

}  // namespace
}  // namespace strider::run
