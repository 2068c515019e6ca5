// Child processes for the benchmarks that run `strider` subcommands apart
// (`strider bench load`): spawn one with its output in a log, wait for it
// with a deadline and its resource usage (peak RSS), read what it wrote.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace strider::bench {

// Milliseconds on the steady clock.
int64_t SteadyMs();

// Runs `args` (args[0] is the program's path) with stdout and stderr
// appended to `log`; the pid, or -1 if it could not start.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log);

struct ChildExit {
  int code = -1;  // exit code; -1 if killed or past the deadline
  bool timed_out = false;
  // Its VmHWM, as last read from /proc while it ran (every 10 ms). Not
  // ru_maxrss: a child spawned with vfork semantics (posix_spawn) inherits
  // the parent's high-water mark at exec in it.
  long peak_rss_kb = 0;
  // Its CPU time, user and system, all threads, start to end (rusage); 0 if
  // it was killed.
  double cpu_seconds = 0;
};
// Waits for `pid` until the steady clock reaches deadline_ms, then kills it.
ChildExit WaitChild(pid_t pid, int64_t deadline_ms);

// The VmHWM (peak resident memory) of a running process, in kB; 0 if it
// cannot be read.
long VmHwmKb(pid_t pid);

// The file's contents without trailing newlines and spaces ("" if missing).
std::string ReadTrimmed(const std::string& path);

// Waits (until deadline_ms) for `path` to hold something: the run's
// endpoint file. "" if it never did or `pid` exited first.
std::string WaitForEndpoint(const std::string& path, pid_t pid, int64_t deadline_ms);

}  // namespace strider::bench
