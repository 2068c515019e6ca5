// Local worker processes for `strider train` and the cluster benchmark: this
// same executable started as `strider worker --connect ENDPOINT`.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace strider::app {

class LocalWorkers {
 public:
  ~LocalWorkers() { Reap(0); }
  // Starts `count` workers with `threads` evaluation threads each (A3C:
  // learner threads), with `extra_args` appended (e.g. {"--algo", "a3c"}).
  void Start(const std::string& endpoint, int count, int threads,
             const std::vector<std::string>& extra_args = {});
  // Waits up to `grace_ms` for them to exit (they do on the coordinator's
  // BYE, when the run is over), then terminates the rest.
  void Reap(int grace_ms = 5000);
  size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

}  // namespace strider::app
