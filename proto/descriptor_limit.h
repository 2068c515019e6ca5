// The process's open-file limit (RLIMIT_NOFILE), which is what bounds how
// many TCP peers a server can hold: every connection is a descriptor (a
// ROUTER socket's peers are not bounded by ZMQ_MAX_SOCKETS, which counts
// sockets). A server raises its soft limit to the hard one at start, and
// holds at most the limit minus a reserve for its own files (checkpoints,
// metrics, logs, ZeroMQ's internal pipes) of peers.
//
//   const proto::DescriptorLimit l = proto::RaiseDescriptorLimit();
//   const int room = proto::PeersWithin(l.soft);
#pragma once

#include <cstdint>
#include <string>

namespace strider::proto {

// Descriptors kept back from peers: the run's files, ZeroMQ's signalling
// pipes and epoll, CURVE's ZAP socket, a referee's threads, stdio.
inline constexpr uint64_t kReservedDescriptors = 64;

struct DescriptorLimit {
  uint64_t before = 0;  // the soft limit found
  uint64_t soft = 0;    // the soft limit now
  uint64_t hard = 0;    // the hard limit (RLIM_INFINITY as UINT64_MAX)
  std::string error;    // why raising failed, if it did (the limit is then `before`)
};

// Raises the soft RLIMIT_NOFILE to the hard limit (capped at the kernel's
// nr_open when the hard limit is infinite). Never fails the caller: an error
// is reported in `error` and the limit stays as it was.
DescriptorLimit RaiseDescriptorLimit();

// How many peers fit within a soft limit of `soft` descriptors (at least 1),
// capped at 1,000,000.
int PeersWithin(uint64_t soft);

// "1024 -> 524288 (the hard limit)" or "524288 (the hard limit)", for a log line.
std::string Describe(const DescriptorLimit& l);

}  // namespace strider::proto
