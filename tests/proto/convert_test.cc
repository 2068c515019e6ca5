// proto/convert.h on the policy fields of EsConfigMsg: an LSTM configuration
// survives the wire, messages of older writers (no fields 19, 20) read as the
// MLP they were, and unknown or missing values are errors that say so.
#include "proto/convert.h"

#include <gtest/gtest.h>

namespace strider::proto {
namespace {

TEST(EsConfigWire, LstmConfigRoundTrips) {
  config::EsConfig c;
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 17;
  wire::EsConfigMsg m;
  ToWire(c, &m);
  EXPECT_EQ(m.policy(), wire::POLICY_LSTM);
  const auto back = FromWire(m);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->policy, common::PolicyKind::kLstm);
  EXPECT_EQ(back->lstm_size, 17);
  EXPECT_TRUE(SameConfig(*back, c));
  config::EsConfig mlp = c;
  mlp.policy = common::PolicyKind::kMlp;
  EXPECT_FALSE(SameConfig(mlp, c));
}

TEST(EsConfigWire, OlderWritersReadAsMlp) {
  wire::EsConfigMsg m;
  ToWire(config::EsConfig{}, &m);
  m.clear_policy();
  m.clear_lstm_size();
  wire::EsConfigMsg old;  // what a writer without fields 19 and 20 sent
  ASSERT_TRUE(old.ParseFromString(m.SerializeAsString()));
  const auto c = FromWire(old);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->policy, common::PolicyKind::kMlp);
  EXPECT_EQ(c->lstm_size, config::EsConfig{}.lstm_size);
}

TEST(EsConfigWire, UnknownPolicyAndMissingOrHugeLstmSizeAreErrors) {
  wire::EsConfigMsg m;
  ToWire(config::EsConfig{}, &m);
  m.set_policy(static_cast<wire::PolicyKind>(7));
  auto c = FromWire(m);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("policy 7 is unknown"), std::string::npos)
      << c.status().message();
  m.set_policy(wire::POLICY_LSTM);
  m.set_lstm_size(0);  // an LSTM config must carry its size
  c = FromWire(m);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("lstm_size must be in [1, 1024]"), std::string::npos);
  m.set_lstm_size(0x80000000u);  // beyond int
  EXPECT_FALSE(FromWire(m).ok());
  m.set_lstm_size(1025);
  EXPECT_FALSE(FromWire(m).ok());
}

}  // namespace
}  // namespace strider::proto
