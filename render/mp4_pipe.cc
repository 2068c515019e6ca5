#include "render/mp4_pipe.h"

#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

extern char** environ;

namespace strider::render {
namespace {

// write() to the pipe with SIGPIPE blocked in this thread, so that an ffmpeg
// that stopped reading makes it fail with EPIPE instead of killing the
// process; a SIGPIPE the write raised is taken off the thread's pending set.
// No signal disposition changes: a library installs no handlers.
ssize_t WriteWithoutSigpipe(int fd, const void* data, size_t size) {
  sigset_t sigpipe, old, pending;
  sigemptyset(&sigpipe);
  sigaddset(&sigpipe, SIGPIPE);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
  pthread_sigmask(SIG_BLOCK, &sigpipe, &old);
  const ssize_t n = write(fd, data, size);
  const int saved = errno;
  if (n < 0 && saved == EPIPE && !was_pending) {
    const timespec now{};
    while (sigtimedwait(&sigpipe, nullptr, &now) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = saved;
  return n;
}

}  // namespace

std::string Mp4Pipe::FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(start, end - start);
    std::string full = dir.empty() ? std::string(".") : dir;
    full.append("/").append(program);
    if (access(full.c_str(), X_OK) == 0) return full;
    start = end + 1;
  }
  return "";
}

StatusOr<std::unique_ptr<Mp4Pipe>> Mp4Pipe::Open(const std::string& path, int width, int height,
                                                 double fps) {
  const std::string ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    return Status::Unavailable("writing " + path +
                               " needs the ffmpeg program, which is not on PATH; "
                               "install it (apt-get install ffmpeg) or write a .gif instead");
  }
  int fds[2];
  if (pipe(fds) != 0)
    return Status::IoError(std::string("cannot create a pipe to ffmpeg: ") + std::strerror(errno));
  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pixel_format",
                                   "rgb24",
                                   "-video_size",
                                   size,
                                   "-framerate",
                                   rate,
                                   "-i",
                                   "-",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-pix_fmt",
                                   "yuv420p",
                                   path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    return Status::IoError("cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  return std::unique_ptr<Mp4Pipe>(new Mp4Pipe(pid, fds[1], path, width, height));
}

Mp4Pipe::~Mp4Pipe() {
  if (fd_ >= 0) (void)Close();
}

Status Mp4Pipe::Add(const RgbImage& frame) {
  if (fd_ < 0) return Status::InvalidArgument("MP4 " + path_ + " is already finished");
  if (frame.width != width_ || frame.height != height_) {
    return Status::InvalidArgument("frame is " + std::to_string(frame.width) + "x" +
                                   std::to_string(frame.height) + " but MP4 " + path_ + " is " +
                                   std::to_string(width_) + "x" + std::to_string(height_));
  }
  const uint8_t* p = frame.rgb.data();
  size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = WriteWithoutSigpipe(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      return Status::IoError("ffmpeg stopped reading frames for " + path_ + " (" +
                             std::strerror(errno) + "); see its messages above");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status Mp4Pipe::Close() {
  close(fd_);
  fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return Status::IoError("ffmpeg failed to encode " + path_ + " (exit status " +
                           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                           "); see its messages above");
  }
  return Status::Ok();
}

Status Mp4Pipe::Finish() {
  if (fd_ < 0) return Status::InvalidArgument("MP4 " + path_ + " is already finished");
  return Close();
}

}  // namespace strider::render
