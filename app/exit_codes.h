// The `strider` program's exit codes, and the one place a Status becomes
// one. Every subcommand returns these; docs/usage.md ("Exit codes") and the
// Kubernetes manifests' pod failure policy (docs/kubernetes.md) rely on them:
//
//   0  finished (a stopped run that checkpointed also exits 0)
//   1  could not do the job: a damaged checkpoint or file, a bind, a
//      program it needs (gnuplot, ffmpeg), a worker that gave up on its server
//   2  bad input on the command line: a flag, a config key or value, a
//      file or folder given that is not there, a worker its server refuses
//      for good (another --algo, another protocol version)
//   3  a read or write failed (disk full, read-only folder, I/O error)
//
// (CLI11's own codes, 100-114 and 127, are for flags the parser refuses.)
#pragma once

#include <string_view>

#include "base/status.h"

namespace strider::app {

inline constexpr int kExitFinished = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitIoFailed = 3;

// The exit code for an error of this kind (0 for OK).
int ExitCodeOf(const Status& s);

// Prints "strider COMMAND: message" on stderr and returns ExitCodeOf(s).
int Fail(std::string_view command, const Status& s);

}  // namespace strider::app
