// Local worker processes for `strider train`, the cluster benchmarks and
// `strider compare`: this same executable started as `strider worker
// --connect ENDPOINT`.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/stop_signals.h"

namespace strider::app {

class LocalWorkers {
 public:
  ~LocalWorkers() { Reap(0); }
  // Starts `count` workers with `threads` evaluation threads each (A3C:
  // learner threads), with `extra_args` appended (e.g. {"--algo", "a3c"}).
  // With `respawn` (`strider train`), a worker that dies (a signal, the OOM
  // killer, a crash: any exit but 0, which is the run's end) is started
  // again under the same name, logged; one that dies 5 times within a
  // minute is left dead, with an error that says so.
  void Start(const std::string& endpoint, int count, int threads,
             const std::vector<std::string>& extra_args = {}, bool respawn = false);
  // Waits up to `grace_ms` for them to exit (they do on the coordinator's
  // BYE, when the run is over), then terminates the rest. No more respawns.
  void Reap(int grace_ms = 5000);
  size_t size() const;
  // Workers started again so far.
  int respawned() const { return respawned_.load(); }

 private:
  struct Slot {
    pid_t pid = -1;                    // -1: not running (could not start, exited, or given up)
    std::vector<int64_t> restarts_ms;  // when it was started again, the last minute
  };
  pid_t SpawnOne(int k) const;
  void Watch();

  std::string exe_, endpoint_;
  int threads_ = 1;
  std::vector<std::string> extra_args_;
  mutable std::mutex mutex_;  // slots_, between Watch's thread and the rest
  std::vector<Slot> slots_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> respawned_{0};
  std::thread watcher_;
};

// A measured run on this machine (`strider bench cluster`, `bench a3c`,
// `compare`): `options` (coordinator::CoordinatorOptions or
// coordinator::A3cServerOptions) in the folder `run_dir`, emptied first
// unless the options resume the run in it, bound to a free loopback port and quiet, served by
// `run(options, stop)` (which returns when the run is over; `stop` is the process's, set by SIGINT
// and SIGTERM: app/stop_signals.h) while `count` local workers of one thread each, with
// `worker_args`, connect; then the workers are reaped with `grace_ms`.
template <typename ServerOptions, typename RunFn>
void RunLocalCluster(ServerOptions options, const std::string& run_dir, int count,
                     const std::vector<std::string>& worker_args, int grace_ms, RunFn run) {
  options.server.bind = "tcp://127.0.0.1:*";
  options.server.run_dir = run_dir;
  options.server.quiet = true;
  if (!options.server.resume) std::filesystem::remove_all(run_dir);
  LocalWorkers local;
  options.server.on_listening = [&](const std::string& endpoint) {
    local.Start(endpoint, count, 1, worker_args);
  };
  run(options, WatchStopSignals());
  local.Reap(grace_ms);
}

}  // namespace strider::app
