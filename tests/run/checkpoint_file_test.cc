// Checkpoint files carry a checksum: a sealed checkpoint reads back as it was
// written, and every single flipped bit, anywhere in an ES or an A3C
// checkpoint file, and every truncation, is refused with an error that says
// the file is damaged. Old files without a checksum still read, marked.
#include "run/checkpoint_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/a3c_shape.h"
#include "coordinator/es_state.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/run_files.h"
#include "tests/support/status_matchers.h"

namespace strider::run {
namespace {

// A real ES checkpoint of a small network, as the coordinator saves it.
std::string EsMessage() {
  config::EsConfig c;
  c.hidden = {3};
  coordinator::EsState state(c);
  wire::EsCheckpoint ckpt;
  ckpt.set_format_version(kCheckpointFormat);
  ckpt.set_run_id("0123456789abcdef");
  state.SaveTo(&ckpt);
  return ckpt.SerializeAsString();
}

std::string A3cMessage() {
  config::A3cConfig c;
  c.hidden = {3};
  const common::ActorCritic model(config::A3cShape(c));
  wire::A3cCheckpoint ckpt;
  ckpt.set_format_version(kA3cCheckpointFormat);
  proto::ToWire(c, ckpt.mutable_config());
  const std::vector<float> params = model.InitParams(c.seed);
  ckpt.mutable_params()->Assign(params.begin(), params.end());
  for (size_t k = 0; k < params.size(); ++k) ckpt.add_rmsprop_v(0);
  proto::ToWire(common::ObsStats(24), ckpt.mutable_obs_totals());
  for (int k = 0; k < c.max_staleness + 2; ++k) ckpt.add_staleness_histogram(0);
  return ckpt.SerializeAsString();
}

TEST(CheckpointFile, ASealedCheckpointReadsBackAsWritten) {
  const std::string message = EsMessage();
  const std::string file = SealCheckpoint(message);
  ASSERT_EQ(file.size(), kCheckpointHeaderBytes + message.size());
  auto u = UnsealCheckpoint(file, "x.pb");
  ASSERT_TRUE(u.ok()) << u.status().message();
  EXPECT_TRUE(u->checksummed);
  EXPECT_EQ(u->message, message);
  EXPECT_OK(ParseCheckpoint(u->message, "x.pb"));
}

// Every bit of the file flipped in turn: the envelope refuses each one.
void ExpectEveryBitFlipRefused(const std::string& message) {
  const std::string file = SealCheckpoint(message);
  int refused = 0, said_damaged = 0;
  for (size_t byte = 0; byte < file.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = file;
      bad[byte] = static_cast<char>(bad[byte] ^ (1 << bit));
      auto u = UnsealCheckpoint(bad, "x.pb");
      refused += !u.ok();
      said_damaged += !u.ok() && u.status().message().find("is damaged") != std::string::npos;
    }
  }
  EXPECT_EQ(refused, static_cast<int>(8 * file.size()));
  EXPECT_EQ(said_damaged, refused);
}

TEST(CheckpointFile, EverySingleBitFlipInAnEsCheckpointIsRefused) {
  ExpectEveryBitFlipRefused(EsMessage());
}

TEST(CheckpointFile, EverySingleBitFlipInAnA3cCheckpointIsRefused) {
  ExpectEveryBitFlipRefused(A3cMessage());
}

TEST(CheckpointFile, EveryTruncationIsRefused) {
  const std::string file = SealCheckpoint(EsMessage());
  for (size_t n = 0; n < file.size(); ++n) {
    EXPECT_FALSE(UnsealCheckpoint(file.substr(0, n), "x.pb").ok()) << n << " bytes";
  }
  EXPECT_FALSE(UnsealCheckpoint(file + "x", "x.pb").ok());
}

TEST(CheckpointFile, AnOldCheckpointWithoutChecksumStillReadsMarkedUnchecked) {
  const std::string message = EsMessage();
  auto u = UnsealCheckpoint(message, "old.pb");
  ASSERT_OK(u);
  EXPECT_FALSE(u->checksummed);
  EXPECT_EQ(u->message, message);
}

TEST(CheckpointFile, OtherFilesAreNotCheckpoints) {
  auto u = UnsealCheckpoint("hello = 1\n", "config.toml");
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.status().message().find("not a strider checkpoint"), std::string::npos);
}

// The file readers (ReadCheckpointBytes, under every command that reads a
// checkpoint) go through the envelope: a damaged file on disk is refused.
TEST(CheckpointFile, TheRunFolderReaderRefusesADamagedFile) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "checkpoint-file-test";
  std::filesystem::create_directories(dir);
  wire::EsCheckpoint ckpt;
  ASSERT_TRUE(ckpt.ParseFromString(EsMessage()));
  const std::string path = (dir / "c.pb").string();
  ASSERT_OK(WriteCheckpointFile(path, ckpt));
  ASSERT_OK(LoadCheckpoint(path));
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  bytes[bytes.size() / 2] ^= 0x10;
  std::ofstream(path, std::ios::binary) << bytes;
  auto bad = LoadCheckpoint(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("is damaged"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(LoadA3cCheckpoint(path).ok());
}

}  // namespace
}  // namespace strider::run
