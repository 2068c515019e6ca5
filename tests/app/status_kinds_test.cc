// Errors keep their kind from where they happen to the edge: a file that is
// not there is kNotFound, a failed read or write kIoError, bytes that do not
// decode kCorruptData, a bad key or value kInvalidArgument; context added on
// the way keeps the kind; one exit code a kind. Real files in a temporary
// folder (the program's exit codes: tests/process/status_kinds_process_test.cc).
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "app/exit_codes.h"
#include "base/status.h"
#include "proto/codec.h"
#include "run/atomic_file.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "run/tensorboard_reader.h"
#include "tests/support/status_matchers.h"
#include "tests/support/test_folder.h"

namespace strider {
namespace {

namespace fs = std::filesystem;

using StatusKinds = testing::FolderTest;

// The code, and the message too when it is not the expected one.
#define EXPECT_KIND(status_expr, kind)                                         \
  do {                                                                         \
    const Status s_ = (status_expr);                                           \
    EXPECT_EQ(static_cast<int>(s_.code()), static_cast<int>(StatusCode::kind)) \
        << #kind << " expected; got \"" << s_.message() << "\"";               \
  } while (0)

TEST_F(StatusKinds, FileErrorsByTheSystemsReason) {
  EXPECT_KIND(Status::FileError(ENOENT, "x"), kNotFound);
  EXPECT_KIND(Status::FileError(ENOTDIR, "x"), kIoError);  // a file where a folder should be
  EXPECT_KIND(Status::FileError(ENOSPC, "x"), kIoError);
  errno = EACCES;
  const Status s = Status::FromErrno("cannot open", "/some/file");
  EXPECT_KIND(s, kIoError);
  EXPECT_EQ(s.message(), "cannot open /some/file: " + std::string(std::strerror(EACCES)));
  EXPECT_KIND(Status::CorruptData("x").Context("while reading"), kCorruptData);
  EXPECT_EQ(Status::CorruptData("x").Context("while reading").message(), "while reading: x");
}

TEST_F(StatusKinds, Checkpoints) {
  EXPECT_KIND(run::ReadCheckpointBytes((dir_ / "nowhere.pb").string()).status(), kNotFound);
  EXPECT_KIND(run::ReadCheckpointBytes(dir_.string()).status(), kNotFound);  // no latest.pb
  const std::string damaged = Write("damaged.pb", std::string(64, '\x17'));
  EXPECT_KIND(run::LoadCheckpoint(damaged).status(), kCorruptData);
  EXPECT_KIND(run::ParseCheckpoint("not a checkpoint", "mem").status(), kCorruptData);
  // A run folder whose checkpoints/ holds nothing good: not there at all
  // (empty), or damaged (a damaged latest.pb only).
  fs::create_directories(dir_ / "run" / "checkpoints");
  auto none = run::NewestGoodCheckpoint((dir_ / "run").string(), "gen-",
                                        [](const run::CheckpointBytes&) { return Status::Ok(); });
  EXPECT_KIND(none.status(), kNotFound);
  Write("run/checkpoints/gen-000001.pb", "garbage");
  auto bad = run::NewestGoodCheckpoint((dir_ / "run").string(), "gen-",
                                       [](const run::CheckpointBytes&) { return Status::Ok(); });
  EXPECT_KIND(bad.status(), kCorruptData);
}

TEST_F(StatusKinds, Writes) {
  // A folder on the path is a regular file: the write cannot happen.
  const std::string file = Write("plain", "x");
  EXPECT_KIND(run::WriteFileAtomically(file + "/sub/out.txt", "bytes"), kIoError);
  EXPECT_KIND(run::WriteFileAtomically((dir_ / "ok.txt").string(), "bytes"), kOk);
}

TEST_F(StatusKinds, ConfigFiles) {
  EXPECT_KIND(run::LoadConfigFile<config::EsConfig>((dir_ / "nowhere.toml").string(), {}).status(),
              kNotFound);
  const std::string unknown = Write("unknown.toml", "no_such_key = 3\n");
  EXPECT_KIND(run::LoadConfigFile<config::EsConfig>(unknown, {}).status(), kInvalidArgument);
  const std::string syntax = Write("syntax.toml", "population = = 3\n");
  EXPECT_KIND(run::LoadConfigFile<config::EsConfig>(syntax, {}).status(), kInvalidArgument);
  const std::string range = Write("range.toml", "population = -4\n");
  EXPECT_KIND(run::LoadConfigFile<config::EsConfig>(range, {}).status(), kInvalidArgument);
}

TEST_F(StatusKinds, EventFiles) {
  EXPECT_KIND(run::ReadEventFile((dir_ / "nowhere").string()).status(), kNotFound);
  const std::string damaged = Write("events", std::string(40, '\x01'));
  EXPECT_KIND(run::ReadEventFile(damaged).status(), kCorruptData);
}

TEST_F(StatusKinds, OneExitCodeAKind) {
  EXPECT_EQ(app::ExitCodeOf(Status::Ok()), app::kExitFinished);
  EXPECT_EQ(app::ExitCodeOf(Status::InvalidArgument("x")), app::kExitBadInput);
  EXPECT_EQ(app::ExitCodeOf(Status::NotFound("x")), app::kExitBadInput);
  EXPECT_EQ(app::ExitCodeOf(Status::CorruptData("x")), app::kExitFailed);
  EXPECT_EQ(app::ExitCodeOf(Status::IoError("x")), app::kExitIoFailed);
  EXPECT_EQ(app::ExitCodeOf(Status::Unavailable("x")), app::kExitFailed);
  EXPECT_EQ(app::ExitCodeOf(proto::Rejected(proto::Reject::kGarbage, "x")), app::kExitFailed);
}

// The tests' matchers fail on an error and say what it was; pass on Ok.
TEST(StatusMatchers, AFailureNamesTheExpressionTheKindAndTheMessage) {
  EXPECT_OK(Status::Ok());
  EXPECT_OK(StatusOr<int>(3));
  EXPECT_NONFATAL_FAILURE(
      EXPECT_OK(Status::NotFound("no such file: x.pb")),
      "Status::NotFound(\"no such file: x.pb\") failed, kind 4: no such file: x.pb");
  EXPECT_NONFATAL_FAILURE(EXPECT_OK(StatusOr<int>(Status::IoError("disk full"))), "disk full");
  EXPECT_FATAL_FAILURE(ASSERT_OK(Status::CorruptData("bad checksum")), "bad checksum");
}

}  // namespace
}  // namespace strider
