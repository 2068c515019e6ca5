#include "run/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "run/write_faults.h"

namespace strider::run {
namespace fs = std::filesystem;

Status WriteFileAtomically(const std::string& path, std::string_view contents,
                           const AtomicWriteOptions& options) {
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) return Status::IoError("cannot create folder " + parent.string() + ": " + ec.message());
  const std::string tmp = path + ".tmp";
  const int fd = sys::Open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, options.mode);
  if (fd < 0) return Status::FromErrno("cannot create", tmp);
  // On any failure the temporary file goes and `path` keeps what it held.
  auto fail = [&](const char* what, bool close_fd) {
    const Status s = Status::FromErrno(what, tmp);
    if (close_fd) ::close(fd);
    ::unlink(tmp.c_str());
    return s;
  };
  // Exactly `mode`, whatever the umask (and whatever an old PATH.tmp had).
  if (::fchmod(fd, options.mode) != 0) return fail("cannot set the mode of", true);
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = sys::Write(fd, contents.data() + done, contents.size() - done, tmp);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write", true);
    }
    done += static_cast<size_t>(n);
  }
  if (sys::Fsync(fd, tmp) != 0) return fail("cannot flush", true);
  if (::close(fd) != 0) return fail("cannot flush", false);
  if (sys::Rename(tmp, path) != 0) return fail("cannot rename", false);
  // The rename itself is durable once the folder is flushed.
  const std::string dir = parent.empty() ? "." : parent.string();
  const int dfd = sys::Open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
  if (dfd < 0) return Status::FromErrno("cannot open folder", dir);
  const bool synced = sys::Fsync(dfd, dir) == 0;
  ::close(dfd);
  if (!synced) return Status::FromErrno("cannot flush folder", dir);
  return Status::Ok();
}

}  // namespace strider::run
