#include "app/local_workers.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include <spdlog/spdlog.h>

extern char** environ;

namespace strider::app {

pid_t LocalWorkers::SpawnOne(int k) const {
  std::vector<std::string> args = {exe_,
                                   "worker",
                                   "--connect",
                                   endpoint_,
                                   "--threads",
                                   std::to_string(threads_),
                                   "--name",
                                   "local-" + std::to_string(k),
                                   "--give-up-after-ms",
                                   "30000"};
  args.insert(args.end(), extra_args_.begin(), extra_args_.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, exe_.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    spdlog::error("cannot start local worker {}: {}", k, std::strerror(errno));
    return -1;
  }
  return pid;
}

void LocalWorkers::Start(const std::string& endpoint, int count, int threads,
                         const std::vector<std::string>& extra_args, bool respawn) {
  std::error_code ec;
  exe_ = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  endpoint_ = endpoint;
  threads_ = threads;
  extra_args_ = extra_args;
  size_t started = 0;
  {
    std::lock_guard lock(mutex_);
    for (int k = 0; k < count; ++k) {
      slots_.push_back({SpawnOne(k), {}});
      started += slots_.back().pid > 0;
    }
  }
  spdlog::info("started {} local worker process(es) x {} thread(s)", started, threads);
  if (respawn) watcher_ = std::thread([this] { Watch(); });
}

void LocalWorkers::Watch() {
  constexpr int kMostRestarts = 5;  // a minute
  while (!stopping_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard lock(mutex_);
    if (stopping_.load()) return;
    const int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                            std::chrono::steady_clock::now().time_since_epoch())
                            .count();
    for (size_t k = 0; k < slots_.size(); ++k) {
      Slot& s = slots_[k];
      int status = 0;
      if (s.pid <= 0 || waitpid(s.pid, &status, WNOHANG) != s.pid) continue;
      s.pid = -1;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;  // the run is over for it
      const std::string how = WIFSIGNALED(status)
                                  ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                  : "exited with status " + std::to_string(WEXITSTATUS(status));
      std::erase_if(s.restarts_ms, [now](int64_t t) { return now - t > 60000; });
      if (static_cast<int>(s.restarts_ms.size()) >= kMostRestarts) {
        spdlog::error(
            "local worker local-{} {}, its {}th death within a minute: not starting it again; "
            "the run goes on with the others (see the worker's lines above for why it dies)",
            k, how, kMostRestarts + 1);
        continue;
      }
      s.pid = SpawnOne(static_cast<int>(k));
      if (s.pid <= 0) continue;
      s.restarts_ms.push_back(now);
      ++respawned_;
      spdlog::warn("local worker local-{} {}: started it again (pid {})", k, how, s.pid);
    }
  }
}

size_t LocalWorkers::size() const {
  std::lock_guard lock(mutex_);
  return slots_.size();
}

void LocalWorkers::Reap(int grace_ms) {
  stopping_.store(true);
  if (watcher_.joinable()) watcher_.join();
  std::lock_guard lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  for (const Slot& s : slots_) {
    if (s.pid <= 0) continue;
    int status = 0;
    while (waitpid(s.pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(s.pid, SIGTERM);
        waitpid(s.pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  slots_.clear();
}

}  // namespace strider::app
