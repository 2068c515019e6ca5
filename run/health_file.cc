#include "run/health_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include <spdlog/spdlog.h>

#include "run/atomic_file.h"

namespace strider::run {

HealthFile::HealthFile(std::string path) : path_(std::move(path)) {}

void HealthFile::Beat() {
  if (path_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (tried_ && now - last_ < std::chrono::seconds(1)) return;
  tried_ = true;
  last_ = now;
  // After the first write only the modification time changes; a file
  // removed meanwhile (ENOENT) is written again.
  if (written_ && utimensat(AT_FDCWD, path_.c_str(), nullptr, 0) == 0) return;
  if (written_ && errno != ENOENT) return Failed(std::string("touch: ") + std::strerror(errno));
  const Status s =
      WriteFileAtomically(path_, "strider pid " + std::to_string(getpid()) + " is alive\n");
  if (!s.ok()) return Failed(s.message());
  written_ = true;
}

void HealthFile::Failed(const std::string& what) {
  if (failures_++ % 100 == 0) {
    spdlog::warn(
        "health file {}: {} ({} failure(s)); a liveness probe reading it will fail: give "
        "--health-file a writable path",
        path_, what, failures_);
  }
}

StatusOr<double> HealthAgeSeconds(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT) {
      return Status::NotFound("no health file " + path +
                              ": the process has not reached its main loop yet, has exited, or "
                              "runs without --health-file " +
                              path);
    }
    return Status::FileError(e, "cannot read the health file " + path + ": " + std::strerror(e));
  }
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<double>(now.tv_sec - st.st_mtim.tv_sec) +
         static_cast<double>(now.tv_nsec - st.st_mtim.tv_nsec) * 1e-9;
}

}  // namespace strider::run
