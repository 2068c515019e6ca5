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

void LocalWorkers::Start(const std::string& endpoint, int count, int threads,
                         const std::vector<std::string>& extra_args) {
  std::error_code ec;
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  for (int k = 0; k < count; ++k) {
    std::vector<std::string> args = {exe,
                                     "worker",
                                     "--connect",
                                     endpoint,
                                     "--threads",
                                     std::to_string(threads),
                                     "--name",
                                     "local-" + std::to_string(k),
                                     "--give-up-after-ms",
                                     "30000"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      spdlog::error("cannot start local worker {}: {}", k, std::strerror(errno));
      continue;
    }
    pids_.push_back(pid);
  }
  spdlog::info("started {} local worker process(es) x {} thread(s)", pids_.size(), threads);
}

void LocalWorkers::Reap(int grace_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  for (pid_t pid : pids_) {
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGTERM);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  pids_.clear();
}

}  // namespace strider::app
