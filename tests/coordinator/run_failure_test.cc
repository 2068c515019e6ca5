// A run's failed write and last checkpoint, shared by both servers: the first
// failure is the one named, and the last words name the position, the write,
// the last good checkpoint and what to do.
#include "coordinator/run_failure.h"

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

TEST(RunFailure, TheFirstFailedWriteIsKept) {
  RunFailure f;
  EXPECT_FALSE(f.failed());
  f.Fail("checkpoint of generation 4", Status::IoError("No space left on device"));
  f.Fail(Status::NotFound("metrics row of generation 4: the folder is gone"));
  EXPECT_TRUE(f.failed());
  EXPECT_EQ(f.failure().message(), "checkpoint of generation 4: No space left on device");
  EXPECT_EQ(f.failure().code(), StatusCode::kIoError);  // its kind kept: the exit code's
}

TEST(RunFailure, AFailureIsNeverOk) {
  RunFailure f;
  f.Fail(Status::Ok());
  EXPECT_TRUE(f.failed());
  EXPECT_EQ(f.failure().code(), StatusCode::kIoError);
}

TEST(RunFailure, LastWordsNameTheLastCheckpointWritten) {
  RunFailure f;
  f.Saved("generation 3");
  f.Fail("checkpoint of generation 4", Status::IoError("No space left on device"));
  EXPECT_EQ(f.LastWords("run abc", "generation 4", "runs/es"),
            "run abc stopped at generation 4: writing the checkpoint of generation 4: No space "
            "left on device. Its last good checkpoint, runs/es/checkpoints/latest.pb (generation "
            "3), is unchanged: free space on the disk or make the run folder writable, then "
            "continue with --resume");
}

TEST(RunFailure, CheckpointedNotesAWrittenOneAndKeepsAFailedOne) {
  RunFailure f;
  EXPECT_TRUE(f.Checkpointed("generation 3", Status::Ok()));
  EXPECT_FALSE(f.failed());
  EXPECT_FALSE(f.Checkpointed("generation 4", Status::IoError("No space left on device")));
  EXPECT_EQ(f.failure().message(), "checkpoint at generation 4: No space left on device");
  EXPECT_NE(f.LastWords("run abc", "generation 4", "runs/es").find("latest.pb (generation 3)"),
            std::string::npos);
}

TEST(RunFailure, LastWordsWithoutACheckpointNameNone) {
  RunFailure f;
  f.Fail(Status::IoError("metrics row at 0 env steps: Read-only file system"));
  EXPECT_EQ(f.LastWords("A3C run xyz", "0 env steps", "runs/a3c"),
            "A3C run xyz stopped at 0 env steps: writing the metrics row at 0 env steps: "
            "Read-only file system. Its last good checkpoint, runs/a3c/checkpoints/latest.pb, is "
            "unchanged: free space on the disk or make the run folder writable, then continue "
            "with --resume");
}

}  // namespace
}  // namespace strider::coordinator
