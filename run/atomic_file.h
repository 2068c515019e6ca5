// The one way strider writes a file that must never be seen half written
// (checkpoints, configs, metrics rewrites, key files, the endpoint): a
// temporary file beside it (PATH.tmp), written in full, fsync'd, renamed over
// PATH, then the folder fsync'd so that the rename itself survives a crash.
// On any failure PATH keeps what it held and the temporary file is removed.
// Its system calls are run/write_faults.h's, which a test can make fail.
#pragma once

#include <sys/types.h>

#include <string>
#include <string_view>

#include "base/status.h"

namespace strider::run {

struct AtomicWriteOptions {
  // The file's permissions, exactly (set with fchmod, whatever the umask):
  // 0600 for a secret key file.
  mode_t mode = 0644;
};

// Writes `contents` to `path` atomically; creates the parent folder. The
// error names the file and the step that failed (create, write, flush,
// rename, flush of the folder).
Status WriteFileAtomically(const std::string& path, std::string_view contents,
                           const AtomicWriteOptions& options = {});

}  // namespace strider::run
