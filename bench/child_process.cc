#include "bench/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

extern char** environ;

namespace strider::bench {

int64_t SteadyMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  if (posix_spawn(&pid, a[0].c_str(), &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

long VmHwmKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return 0;
}

ChildExit WaitChild(pid_t pid, int64_t deadline_ms) {
  ChildExit e;
  int status = 0;
  struct rusage ru {};
  pid_t got = 0;
  while ((got = wait4(pid, &status, WNOHANG, &ru)) == 0 && SteadyMs() < deadline_ms) {
    e.peak_rss_kb = std::max(e.peak_rss_kb, VmHwmKb(pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (got != pid) {
    kill(pid, SIGKILL);
    wait4(pid, &status, 0, &ru);
    e.timed_out = true;
  }
  e.code = !e.timed_out && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!e.timed_out) {
    e.cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                    1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  return e;
}

std::string ReadTrimmed(const std::string& path) {
  std::ifstream in(path);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string WaitForEndpoint(const std::string& path, pid_t pid, int64_t deadline_ms) {
  while (SteadyMs() < deadline_ms) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return "";
    std::string endpoint = ReadTrimmed(path);
    if (!endpoint.empty()) return endpoint;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "";
}

}  // namespace strider::bench
