// The run folder's writers under an armed write fault (run/write_faults.h),
// without root: a full disk, a read-only folder, a failing device at each step
// of the atomic writer, checkpoints, metrics rows and TensorBoard event files.
// Each failure is kIoError with the errno's text and names the file; what the
// file held before stays, whole, and no temporary file is left behind.
#include "run/write_faults.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "run/atomic_file.h"
#include "run/run_files.h"
#include "run/tensorboard_writer.h"
#include "tests/support/status_matchers.h"

namespace strider::run {
namespace {

namespace fs = std::filesystem;

class WriteFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("strider-write-faults-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    DisarmWriteFaults();
    fs::remove_all(dir_);
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  // The folder holds no PATH.tmp.
  void ExpectNoTemporaryFile(const std::string& folder) {
    for (const auto& e : fs::recursive_directory_iterator(folder)) {
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    }
  }
  std::string dir_;
};

// An I/O error whose message holds every one of `parts`.
void ExpectIoError(const Status& s, const std::vector<std::string>& parts) {
  EXPECT_EQ(s.code(), StatusCode::kIoError) << s.message();
  for (const std::string& part : parts) {
    EXPECT_NE(s.message().find(part), std::string::npos) << part << " not in: " << s.message();
  }
}

wire::EsCheckpoint Generation(uint64_t g) {
  wire::EsCheckpoint c;
  c.set_format_version(kCheckpointFormat);
  c.set_generation(g);
  c.add_params(static_cast<float>(g) + 0.5f);
  return c;
}

TEST_F(WriteFaults, UnarmedEveryWriteIsTheSystemsOwn) {
  const std::string path = dir_ + "/a/file";
  ASSERT_OK(WriteFileAtomically(path, "bytes"));
  EXPECT_EQ(Read(path), "bytes");
  ArmWriteFault({.path_part = "elsewhere/"});
  ASSERT_OK(WriteFileAtomically(path, "other"));
  EXPECT_EQ(Read(path), "other");
}

// One fault at each step of the atomic writer: the step named, the errno's
// text, the file as it was, no temporary file.
TEST_F(WriteFaults, EachStepOfAnAtomicWriteFailsWithItsErrnoAndKeepsTheFile) {
  const std::string path = dir_ + "/file";
  ASSERT_OK(WriteFileAtomically(path, "before"));
  struct Case {
    WriteStep step;
    int error;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {WriteStep::kOpen, EROFS, {"cannot create", path + ".tmp", "Read-only file system"}},
      {WriteStep::kWrite, ENOSPC, {"cannot write", path + ".tmp", "No space left on device"}},
      {WriteStep::kSync, EIO, {"cannot flush", path + ".tmp", "Input/output error"}},
      {WriteStep::kRename, EROFS, {"cannot rename", path + ".tmp", "Read-only file system"}},
      {WriteStep::kWrite, EDQUOT, {"cannot write", "Disk quota exceeded"}},
  };
  for (const Case& c : cases) {
    ArmWriteFault({.path_part = "/file", .step = c.step, .error = c.error});
    ExpectIoError(WriteFileAtomically(path, "after"), c.parts);
    EXPECT_EQ(Read(path), "before");
    ExpectNoTemporaryFile(dir_);
  }
  DisarmWriteFaults();
  ASSERT_OK(WriteFileAtomically(path, "after"));
  EXPECT_EQ(Read(path), "after");
}

// The folder's flush after the rename: the file is written, the error names
// the folder.
TEST_F(WriteFaults, AFolderThatCannotBeFlushedIsNamed) {
  ArmWriteFault({.path_part = dir_ + "/sub", .step = WriteStep::kSync, .error = EIO, .after = 1});
  ExpectIoError(WriteFileAtomically(dir_ + "/sub/file", "x"),
                {"cannot flush folder", dir_ + "/sub", "Input/output error"});
}

// after = N: N matching calls go through, then every one fails until disarmed.
TEST_F(WriteFaults, AfterNMatchingCallsEveryOneFailsUntilDisarmed) {
  ArmWriteFault({.path_part = "counted", .step = WriteStep::kOpen, .error = ENOSPC, .after = 2});
  EXPECT_OK(WriteFileAtomically(dir_ + "/other", "x"));  // not counted: no match
  EXPECT_OK(WriteFileAtomically(dir_ + "/counted-1", "x"));
  EXPECT_OK(WriteFileAtomically(dir_ + "/counted-2", "x"));
  for (int k = 3; k <= 5; ++k) {
    ExpectIoError(WriteFileAtomically(dir_ + "/counted-" + std::to_string(k), "x"),
                  {"No space left on device"});
  }
  EXPECT_OK(WriteFileAtomically(dir_ + "/other", "y"));
  DisarmWriteFaults();
  EXPECT_OK(WriteFileAtomically(dir_ + "/counted-6", "x"));
  // Armed again, the count starts again.
  ArmWriteFault({.path_part = "counted", .step = WriteStep::kOpen, .error = ENOSPC, .after = 1});
  EXPECT_OK(WriteFileAtomically(dir_ + "/counted-7", "x"));
  EXPECT_FALSE(WriteFileAtomically(dir_ + "/counted-8", "x").ok());
}

// A disk that fills up between two generations: the third save fails, and
// latest.pb is still the second generation's, whole, its checksum good.
TEST_F(WriteFaults, ADiskFullMidRunKeepsTheLastGoodCheckpointChecksummed) {
  const std::string run = dir_ + "/run";
  ASSERT_OK(SaveCheckpoint(run, Generation(0)));
  ASSERT_OK(SaveCheckpoint(run, Generation(1)));
  const std::string latest = run + "/checkpoints/latest.pb";
  const std::string kept = Read(latest);
  ArmWriteFault({.path_part = "checkpoints/", .step = WriteStep::kWrite, .error = ENOSPC});
  ExpectIoError(SaveCheckpoint(run, Generation(2)),
                {"cannot write", "gen-000002.pb", "No space left on device"});
  EXPECT_EQ(Read(latest), kept);
  EXPECT_FALSE(fs::exists(run + "/checkpoints/gen-000002.pb"));
  ExpectNoTemporaryFile(run);
  bool checksummed = false;
  const auto loaded = LoadCheckpoint(run, &checksummed);
  ASSERT_OK(loaded);
  EXPECT_EQ(loaded->generation(), 1u);
  EXPECT_TRUE(checksummed);
  // The disk has room again: the next save goes through.
  DisarmWriteFaults();
  ASSERT_OK(SaveCheckpoint(run, Generation(2)));
  EXPECT_EQ(LoadCheckpoint(run)->generation(), 2u);
}

// A checkpoints/ folder that turned read-only: gen-N.pb written, latest.pb not.
TEST_F(WriteFaults, AReadOnlyCheckpointsFolderKeepsLatest) {
  const std::string run = dir_ + "/run";
  ASSERT_OK(SaveCheckpoint(run, Generation(0)));
  ArmWriteFault({.path_part = "latest.pb", .step = WriteStep::kOpen, .error = EROFS});
  ExpectIoError(SaveCheckpoint(run, Generation(1)),
                {"cannot create", "latest.pb.tmp", "Read-only file system"});
  EXPECT_EQ(LoadCheckpoint(run)->generation(), 0u);
  EXPECT_EQ(LoadCheckpoint(run + "/checkpoints/gen-000001.pb")->generation(), 1u);
}

// A metrics row that cannot be written: kIoError naming metrics.jsonl, and
// the rows before it untouched (no torn line).
TEST_F(WriteFaults, AMetricsRowThatCannotBeWrittenLeavesTheRowsBefore) {
  ASSERT_OK(AppendMetricsLine(dir_, R"({"generation":0})"));
  ArmWriteFault({.path_part = "metrics.jsonl", .step = WriteStep::kWrite, .error = ENOSPC});
  ExpectIoError(AppendMetricsLine(dir_, R"({"generation":1})"),
                {"cannot append to", dir_ + "/metrics.jsonl", "No space left on device"});
  ArmWriteFault({.path_part = "metrics.jsonl", .step = WriteStep::kOpen, .error = EROFS});
  ExpectIoError(AppendMetricsLine(dir_, R"({"generation":1})"),
                {"cannot open", "Read-only file system"});
  EXPECT_EQ(Read(dir_ + "/metrics.jsonl"), "{\"generation\":0}\n");
  // Rewritten on --resume: the atomic writer's fault, the rows still there.
  ArmWriteFault({.path_part = "metrics.jsonl", .step = WriteStep::kRename, .error = EIO});
  ExpectIoError(TruncateMetrics(dir_, 0), {"cannot rename", "Input/output error"});
  EXPECT_EQ(Read(dir_ + "/metrics.jsonl"), "{\"generation\":0}\n");
}

TEST_F(WriteFaults, AnEventFileThatCannotBeWrittenIsAnIoError) {
  auto w = TensorBoardWriter::Open(dir_);
  ASSERT_OK(w);
  ArmWriteFault({.path_part = "events.out.tfevents", .step = WriteStep::kWrite, .error = ENOSPC});
  ExpectIoError(w->AddScalars(1, 0.0, {{"return", 1.0f}}),
                {"cannot write", "events.out.tfevents", "No space left on device"});
  DisarmWriteFaults();
  EXPECT_OK(w->AddScalars(1, 0.0, {{"return", 1.0f}}));
}

TEST(WriteFaultText, ParsesEveryPart) {
  const auto f = ParseWriteFault("checkpoints/:write:ENOSPC:after=6");
  ASSERT_OK(f);
  EXPECT_EQ(f->path_part, "checkpoints/");
  EXPECT_EQ(f->step, WriteStep::kWrite);
  EXPECT_EQ(f->error, ENOSPC);
  EXPECT_EQ(f->after, 6);
  const auto g = ParseWriteFault(":rename:5");
  ASSERT_OK(g);
  EXPECT_EQ(g->path_part, "");
  EXPECT_EQ(g->step, WriteStep::kRename);
  EXPECT_EQ(g->error, 5);
  EXPECT_EQ(g->after, 0);
  EXPECT_EQ(ParseWriteFault("x:open:EROFS")->error, EROFS);
  EXPECT_EQ(ParseWriteFault("x:fsync:EIO")->step, WriteStep::kSync);
}

TEST(WriteFaultText, ABadTextIsRefusedNamingThePart) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "3 or 4 parts"},
      {"checkpoints/:write", "3 or 4 parts"},
      {"a:b:c:d:e", "3 or 4 parts"},
      {"checkpoints/:close:ENOSPC", "step \"close\""},
      {"checkpoints/:write:ENOPE", "errno \"ENOPE\""},
      {"checkpoints/:write:-3", "errno \"-3\""},
      {"checkpoints/:write:ENOSPC:after=x", "\"after=x\""},
      {"checkpoints/:write:ENOSPC:after=-1", "\"after=-1\""},
      {"checkpoints/:write:ENOSPC:before=1", "\"before=1\""},
  };
  for (const auto& [text, part] : cases) {
    const auto f = ParseWriteFault(text);
    ASSERT_FALSE(f.ok()) << text;
    EXPECT_EQ(f.status().code(), StatusCode::kInvalidArgument) << text;
    EXPECT_NE(f.status().message().find(part), std::string::npos) << f.status().message();
  }
}

}  // namespace
}  // namespace strider::run
