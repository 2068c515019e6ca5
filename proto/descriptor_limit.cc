#include "proto/descriptor_limit.h"

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace strider::proto {
namespace {

uint64_t AsCount(rlim_t v) { return v == RLIM_INFINITY ? UINT64_MAX : static_cast<uint64_t>(v); }

// The kernel's ceiling for any process's descriptors (fs.nr_open).
uint64_t NrOpen() {
  std::ifstream f("/proc/sys/fs/nr_open");
  uint64_t n = 0;
  if (f >> n && n > 0) return n;
  return 1048576;
}

}  // namespace

DescriptorLimit RaiseDescriptorLimit() {
  DescriptorLimit l;
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0) {
    l.error = std::string("getrlimit(RLIMIT_NOFILE): ") + std::strerror(errno);
    l.before = l.soft = l.hard = 1024;
    return l;
  }
  l.before = l.soft = AsCount(r.rlim_cur);
  l.hard = AsCount(r.rlim_max);
  const uint64_t target = std::min(l.hard, NrOpen());
  if (l.soft >= target) return l;
  rlimit raised = r;
  raised.rlim_cur = static_cast<rlim_t>(target);
  if (setrlimit(RLIMIT_NOFILE, &raised) != 0) {
    l.error = std::string("setrlimit(RLIMIT_NOFILE, ") + std::to_string(target) +
              "): " + std::strerror(errno);
    return l;
  }
  l.soft = target;
  return l;
}

int PeersWithin(uint64_t soft) {
  const uint64_t room = soft > 2 * kReservedDescriptors ? soft - kReservedDescriptors : soft / 2;
  return static_cast<int>(std::clamp<uint64_t>(room, 1, 1000000));
}

std::string Describe(const DescriptorLimit& l) {
  const std::string hard = l.hard == UINT64_MAX ? "unlimited" : std::to_string(l.hard);
  std::string s = l.before == l.soft ? std::to_string(l.soft)
                                     : std::to_string(l.before) + " -> " + std::to_string(l.soft);
  return s + " (hard limit " + hard + ")";
}

}  // namespace strider::proto
