// Limits checked up front: config validation computes a run's parameter
// count and its largest message and checkpoint file, and refuses what the
// limits (config/size_limits.h) cannot carry, naming the limit, before
// anything starts (`strider train` refusing one:
// tests/process/size_limits_process_test.cc). The computed sizes bound the
// real ones from above, closely.
#include "config/size_limits.h"

#include <gtest/gtest.h>

#include "common/policy_network.h"
#include "config/a3c_config.h"
#include "config/a3c_shape.h"
#include "config/es_config.h"
#include "coordinator/es_state.h"
#include "proto/convert.h"
#include "run/checkpoint_file.h"
#include "run/run_files.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

TEST(SizeLimits, TheDefaultConfigsFitWithRoomToSpare) {
  EXPECT_OK(config::ValidateEsConfig(config::EsConfig{}));
  EXPECT_OK(config::ValidateA3cConfig(config::A3cConfig{}));
  const auto es = config::EsRunSizes(config::EsConfig{});
  EXPECT_EQ(es.params, 2804);
  EXPECT_LT(es.message_bytes, 16u << 10);
  EXPECT_EQ(config::A3cRunSizes(config::A3cConfig{}).params, 11849);
}

TEST(SizeLimits, AnEsNetworkTooLargeForAMessageIsRefusedNamingTheLimit) {
  config::EsConfig c;
  c.hidden = {4096, 4096};  // 16.9 M parameters: 64.5 MB of them per generation
  const Status s = config::ValidateEsConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("16900100 parameters"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("64.0 MB limit on a message"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("256.0 MB limit on a checkpoint"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("hidden [4096, 4096]"), std::string::npos) << s.message();
}

TEST(SizeLimits, AnEsCheckpointBeyondProtobufsTwoGigabytesIsRefused) {
  config::EsConfig c;
  c.hidden = std::vector<int>(8, 4096);  // 117 M parameters, a 2.3 GB checkpoint
  const Status s = config::ValidateEsConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("limit on a checkpoint"), std::string::npos) << s.message();
}

TEST(SizeLimits, AnLstmPolicyIsSizedWithItsCell) {
  config::EsConfig c;
  c.history = 64;
  c.hidden = {2048, 2048};
  ASSERT_TRUE(config::ValidateEsConfig(c).ok()) << config::ValidateEsConfig(c).message();
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 1024;  // the cell's 10 M parameters take it over the message limit
  EXPECT_EQ(config::EsRunSizes(c).params, common::PolicyNumParams(c));
  const Status s = config::ValidateEsConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("lstm 1024"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("limit on a message"), std::string::npos) << s.message();
}

TEST(SizeLimits, AnEsNetworkJustWithinTheLimitsPasses) {
  config::EsConfig c;
  c.hidden = {3000, 3000};  // 9.1 M parameters, a 182 MB checkpoint
  EXPECT_TRUE(config::ValidateEsConfig(c).ok()) << config::ValidateEsConfig(c).message();
}

TEST(SizeLimits, AnA3cNetworkTooLargeForAMessageIsRefused) {
  config::A3cConfig c;
  c.hidden = {4096, 4096};
  const Status s = config::ValidateA3cConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("limit on a message"), std::string::npos) << s.message();
}

// The convolutions are counted, and the refusal names them and says how
// many parameters would fit.
TEST(SizeLimits, AConvolutionalNetworkIsSizedWithItsConvolutionsAndTheRefusalSaysWhatFits) {
  config::A3cConfig c;
  c.policy = common::PolicyKind::kLstm;
  c.history = 4;
  c.lstm_size = 128;
  c.conv = {32, 32, 64, 64};
  c.conv_kernels = {3, 3, 2, 1};
  ASSERT_TRUE(config::ValidateA3cConfig(c).ok()) << config::ValidateA3cConfig(c).message();
  const int64_t source = config::A3cRunSizes(c).params;
  EXPECT_GT(source, 11840 + 885248);  // the convolutions and the cell, then the heads
  EXPECT_LT(source, 1000000);
  config::EsConfig es = config::PolicyConfigOf(c);
  ASSERT_OK(config::ValidateEsConfig(es));
  EXPECT_EQ(config::EsRunSizes(es).params, common::PolicyNumParams(es));
  c.conv = {1024, 1024};  // 25 M convolution weights, a 13.6 M cell
  c.conv_kernels = {24, 24};
  for (const Status& s :
       {config::ValidateA3cConfig(c), config::ValidateEsConfig(config::PolicyConfigOf(c))}) {
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("conv [1024, 1024] kernels [24, 24]"), std::string::npos)
        << s.message();
    EXPECT_NE(s.message().find("parameters fit)"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("fewer conv channels"), std::string::npos) << s.message();
  }
}

TEST(SizeLimits, TheComputedSizesBoundTheRealMessageAndCheckpointClosely) {
  config::EsConfig c;
  c.hidden = {64, 32};
  c.history = 3;
  c.pairs_per_unit = 7;
  const auto sizes = config::EsRunSizes(c);
  coordinator::EsState state(c);
  wire::WorkUnit unit;
  unit.set_generation(1u << 30);
  unit.set_unit_id(1u << 30);
  unit.set_kind(wire::TRAIN);
  for (uint32_t k = 0; k < 7; ++k) unit.add_items(4000000000u + k);
  state.FillGenerationData(unit.mutable_data());
  const size_t message = unit.ByteSizeLong();
  EXPECT_LE(message, sizes.message_bytes);
  EXPECT_GE(message + 2048, sizes.message_bytes);
  wire::EsCheckpoint ckpt;
  ckpt.set_format_version(run::kCheckpointFormat);
  ckpt.set_run_id("0123456789abcdef");
  state.SaveTo(&ckpt);
  const size_t file = run::SealCheckpoint(ckpt.SerializeAsString()).size();
  EXPECT_LE(file, sizes.checkpoint_bytes);
  EXPECT_GE(file + 4096, sizes.checkpoint_bytes);
}

}  // namespace
}  // namespace strider
