// A process's own liveness, for a container's liveness probe: the main loop
// of the coordinator, the parameter server and each worker calls Beat() on
// every turn, which refreshes the file's modification time at most once a
// second. A loop that stops turning (a deadlock, a peer or a disk that never
// answers) leaves the file to age; `strider health FILE --max-age S` (what
// deploy/k8s/'s livenessProbe runs) fails once it is older than S seconds,
// and the orchestrator restarts the process.
//
//   run::HealthFile health(options.health_file);  // empty path: off
//   for (;;) { ...; health.Beat(); }
//
// A beat that cannot be written (a full or read-only disk) is logged (the
// first time, then every 100th) and counted, never fatal: the probe then
// fails, which is the point.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "base/status.h"

namespace strider::run {

class HealthFile {
 public:
  explicit HealthFile(std::string path);  // empty: Beat() does nothing
  HealthFile(const HealthFile&) = delete;
  HealthFile& operator=(const HealthFile&) = delete;

  // Refreshes the file if the last beat is a second old or more (the first
  // call writes it, atomically, with the process id). Cheap otherwise.
  void Beat();

  const std::string& path() const { return path_; }
  int failures() const { return failures_; }  // beats that could not be written

 private:
  void Failed(const std::string& what);

  std::string path_;
  bool tried_ = false;    // a beat was attempted (then at most one a second)
  bool written_ = false;  // the file was written once (then only its time changes)
  std::chrono::steady_clock::time_point last_{};
  int failures_ = 0;
};

// Seconds since `path` was last beaten (its modification time against the
// wall clock); an error that names the file if it is missing or unreadable.
StatusOr<double> HealthAgeSeconds(const std::string& path);

}  // namespace strider::run
