// Real child processes for the cluster tests: spawn `strider` subcommands,
// signal them, wait with a deadline (for them, or for what they write).
// Children that are still alive when the Process is destroyed are killed, so
// a failing test leaves nothing behind.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bench/child_process.h"

namespace strider::testing {

class Process {
 public:
  // Runs STRIDER_BINARY with `args`; output goes to `log` (appended). A
  // `prefix` runs it through another program that then execs it (so the pid
  // is still strider's), e.g. {"/usr/sbin/ip", "netns", "exec", "ns1"}.
  Process(const std::vector<std::string>& args, const std::string& log,
          const std::vector<std::string>& prefix = {}) {
    std::vector<std::string> full = prefix;
    full.push_back(STRIDER_BINARY);
    full.insert(full.end(), args.begin(), args.end());
    pid_ = bench::Spawn(full, log);
  }
  Process(const Process&) = delete;
  ~Process() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  void Signal(int sig) { kill(pid_, sig); }
  // The exit code, or -1 if it did not exit within `timeout` (or was killed).
  int Wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs strider with `args` to its exit (at most `timeout`); its exit code
// (-1 for none), and its output (written to `log`, emptied first) in *out.
inline int RunStrider(const std::vector<std::string>& args, const std::string& log,
                      std::string* out,
                      std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
  std::remove(log.c_str());
  Process p(args, log);
  const int rc = p.Wait(timeout);
  *out = ReadFile(log);
  return rc;
}

// A command line `a` with the flags `b` after it.
inline std::vector<std::string> With(std::vector<std::string> a,
                                     const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// How many times `needle` stands in `text` (overlapping ones counted).
inline size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// Waits until `path` holds `needle` at least `n` times; the seconds waited,
// or -1 on timeout.
inline double WaitFor(const std::string& path, const std::string& needle, size_t n,
                      std::chrono::milliseconds timeout) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < timeout) {
    if (Count(ReadFile(path), needle) >= n) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

// Waits until `path` exists and is non-empty; returns its contents (trimmed).
inline std::string WaitForFile(const std::string& path, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    std::string s = ReadFile(path);
    if (!s.empty()) {
      while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return "";
}

// A fresh folder under the test's temporary directory.
inline std::string FreshDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("strider-test-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// What a strider command printed, and how it exited.
struct CommandOutput {
  int exit_code = -1;  // -1: ended by a signal
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs `strider ARGS` (`args`: the rest of a shell command line) to its exit,
// its stdout and stderr kept apart.
inline CommandOutput RunStriderCommand(const std::string& args) {
  static int calls = 0;
  const std::string err = FreshDir("command-" + std::to_string(++calls)) + "/stderr";
  const std::string cmd = std::string(STRIDER_BINARY) + " " + args + " 2>" + err;
  CommandOutput r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = p ? pclose(p) : -1;
  r.exit_code = status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = ReadFile(err);
  return r;
}

// Sets `path`'s modification time `seconds` into the past.
inline void Age(const std::string& path, int seconds) {
  timespec times[2];
  clock_gettime(CLOCK_REALTIME, &times[0]);
  times[0].tv_sec -= seconds;
  times[1] = times[0];
  ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

}  // namespace strider::testing
