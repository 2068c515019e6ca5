#include "run/write_faults.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace strider::run {
namespace {

// The armed fault. `g_armed` is all an unarmed call reads (relaxed: arming is
// a test's setup, done before the writes it is meant to fail).
std::atomic<bool> g_armed{false};
std::mutex g_mu;
WriteFault g_fault;  // guarded by g_mu
int g_seen = 0;      // matching calls so far; guarded by g_mu

constexpr std::array<std::pair<std::string_view, WriteStep>, 4> kSteps = {{
    {"open", WriteStep::kOpen},
    {"write", WriteStep::kWrite},
    {"fsync", WriteStep::kSync},
    {"rename", WriteStep::kRename},
}};

constexpr std::array<std::pair<std::string_view, int>, 6> kErrors = {{
    {"ENOSPC", ENOSPC},
    {"EROFS", EROFS},
    {"EIO", EIO},
    {"EDQUOT", EDQUOT},
    {"EACCES", EACCES},
    {"EFBIG", EFBIG},
}};

bool ParseInt(std::string_view text, int* out) {
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, *out);
  return ec == std::errc() && p == end && !text.empty();
}

// `v` in double quotes (built by appending: GCC 12 warns, wrongly, on
// "\"" + std::string(v)).
std::string Quoted(std::string_view v) {
  std::string q = "\"";
  q.append(v);
  q += '"';
  return q;
}

}  // namespace

void ArmWriteFault(const WriteFault& fault) {
  std::lock_guard lock(g_mu);
  g_fault = fault;
  g_seen = 0;
  g_armed.store(true, std::memory_order_relaxed);
}

void DisarmWriteFaults() {
  std::lock_guard lock(g_mu);
  g_armed.store(false, std::memory_order_relaxed);
}

StatusOr<WriteFault> ParseWriteFault(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return Status::InvalidArgument("write fault " + Quoted(text) + ": " + why +
                                   " (PATH_PART:STEP:ERRNO[:after=N], e.g. "
                                   "checkpoints/:write:ENOSPC:after=6)");
  };
  std::vector<std::string_view> parts;
  for (size_t start = 0;;) {
    const size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3 && parts.size() != 4) return bad("3 or 4 parts separated by ':'");
  WriteFault f;
  f.path_part = std::string(parts[0]);
  bool known = false;
  for (const auto& [name, step] : kSteps) {
    if (parts[1] == name) {
      f.step = step;
      known = true;
    }
  }
  if (!known) return bad("step " + Quoted(parts[1]) + " is not open, write, fsync or rename");
  known = ParseInt(parts[2], &f.error) && f.error > 0;
  for (const auto& [name, err] : kErrors) {
    if (parts[2] == name) {
      f.error = err;
      known = true;
    }
  }
  if (!known) return bad("errno " + Quoted(parts[2]) + " is not a known name or a number");
  if (parts.size() == 4) {
    constexpr std::string_view kAfter = "after=";
    if (parts[3].substr(0, kAfter.size()) != kAfter ||
        !ParseInt(parts[3].substr(kAfter.size()), &f.after) || f.after < 0) {
      return bad(Quoted(parts[3]) + " is not after=N with N >= 0");
    }
  }
  return f;
}

namespace sys {

int Injected(WriteStep step, const std::string& path) {
  if (!g_armed.load(std::memory_order_relaxed)) return 0;
  std::lock_guard lock(g_mu);
  if (!g_armed.load(std::memory_order_relaxed) || g_fault.step != step ||
      path.find(g_fault.path_part) == std::string::npos) {
    return 0;
  }
  return g_seen++ < g_fault.after ? 0 : g_fault.error;
}

int Open(const std::string& path, int flags, mode_t mode) {
  if (const int err = Injected(WriteStep::kOpen, path)) {
    errno = err;
    return -1;
  }
  return ::open(path.c_str(), flags, mode);
}

ssize_t Write(int fd, const void* data, size_t size, const std::string& path) {
  if (const int err = Injected(WriteStep::kWrite, path)) {
    errno = err;
    return -1;
  }
  return ::write(fd, data, size);
}

int Fsync(int fd, const std::string& path) {
  if (const int err = Injected(WriteStep::kSync, path)) {
    errno = err;
    return -1;
  }
  return ::fsync(fd);
}

int Rename(const std::string& from, const std::string& to) {
  if (const int err = Injected(WriteStep::kRename, from)) {
    errno = err;
    return -1;
  }
  return ::rename(from.c_str(), to.c_str());
}

}  // namespace sys
}  // namespace strider::run
