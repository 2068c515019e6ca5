// The seam under every file the run folder's writers write (the atomic
// writer, metrics rows, TensorBoard event files): the system calls they make,
// and the one fault a test may arm in their place, so that a full disk, a
// read-only folder or a failing device are tested without root and without
// mounts (tests/run/write_faults_test.cc, tests/process/write_failure_test.cc).
//
// Nothing in the libraries arms a fault. A test arms it by calling
// ArmWriteFault; a test build's `strider` program (STRIDER_TESTS=ON, never the
// image's nor the quickstart's) arms it from the environment variable
// STRIDER_TEST_WRITE_FAULT before it runs a subcommand (app/main.cc). With no
// fault armed each call below is the system call, after one relaxed atomic
// load.
#pragma once

#include <sys/types.h>

#include <cerrno>
#include <string>
#include <string_view>

#include "base/status.h"

namespace strider::run {

// The step of a write that a fault fails.
enum class WriteStep {
  kOpen,    // opening (creating) the file, or opening its folder to flush it
  kWrite,   // a write of its bytes
  kSync,    // fsync of the file or of its folder
  kRename,  // the rename of the temporary file over the file
};

struct WriteFault {
  // The files it fails: those whose path holds this ("" = every file). The
  // atomic writer's steps name its temporary file, PATH.tmp, and its folder.
  std::string path_part;
  WriteStep step = WriteStep::kWrite;
  int error = ENOSPC;  // the errno the call fails with
  // How many matching calls succeed before the first that fails; every
  // matching call after it fails too (a full disk stays full).
  int after = 0;
};

// Arms `fault` in this process, replacing the one armed before, with its
// count of matching calls at 0. Thread-safe; for tests only.
void ArmWriteFault(const WriteFault& fault);
// No fault any more: every call is the system call again.
void DisarmWriteFaults();

// The test hook's text, "PATH_PART:STEP:ERRNO[:after=N]": STEP one of open,
// write, fsync, rename; ERRNO a name (ENOSPC, EROFS, EIO, EDQUOT, EACCES,
// EFBIG) or a number; e.g. "checkpoints/:write:ENOSPC:after=6". A bad text is
// kInvalidArgument naming the part.
StatusOr<WriteFault> ParseWriteFault(std::string_view text);

// The calls. Each fails as the system call would (-1 with errno set) when the
// armed fault matches `path`, else is the system call.
namespace sys {
int Open(const std::string& path, int flags, mode_t mode);
ssize_t Write(int fd, const void* data, size_t size, const std::string& path);
int Fsync(int fd, const std::string& path);
int Rename(const std::string& from, const std::string& to);
// For writers through stdio (TensorBoard event files): the errno the armed
// fault fails `step` on `path` with, or 0 to go ahead.
int Injected(WriteStep step, const std::string& path);
}  // namespace sys

}  // namespace strider::run
