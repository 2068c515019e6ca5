// strider seal CHECKPOINT...: gives checkpoints written before checksums (a
// bare message, read unchecked, with a note) the checksummed envelope of
// run/checkpoint_file.h, in place and atomically, after checking that
// the message parses as an ES or A3C checkpoint. Files already sealed are left
// as they are; a damaged one is refused. The message's bytes do not change, so
// `strider inspect` prints the same lines before and after.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "run/a3c_checkpoint.h"
#include "run/checkpoint_file.h"
#include "run/run_files.h"

namespace strider::app {
namespace {

// 0 sealed or already sealed, else the exit code of why not (app/exit_codes.h).
int SealOne(const std::string& path) {
  auto fail = [](const Status& s) { return Fail("seal", s); };
  auto file = run::ReadCheckpointBytes(path);
  if (!file.ok()) return fail(file.status());
  if (file->checksummed) {
    std::printf("%s: already checksummed, left as it is\n", file->path.c_str());
    return 0;
  }
  auto kind = run::CheckpointAlgorithm(file->bytes, file->path);
  if (!kind.ok()) return fail(kind.status());
  if (*kind == run::CheckpointKind::kA3c) {
    auto c = run::ParseA3cCheckpoint(file->bytes, file->path);
    if (!c.ok()) return fail(c.status());
  } else {
    auto c = run::ParseCheckpoint(file->bytes, file->path);
    if (!c.ok()) return fail(c.status());
  }
  const Status s = run::WriteFileAtomically(file->path, run::SealCheckpoint(file->bytes));
  if (!s.ok()) return fail(Status::Error(s.code(), s.message() + " (the file is unchanged)"));
  std::printf("%s: sealed (%s checkpoint, %zu bytes of message, CRC32C added)\n",
              file->path.c_str(), *kind == run::CheckpointKind::kA3c ? "A3C" : "ES",
              file->bytes.size());
  return 0;
}

}  // namespace

void RegisterSeal(CLI::App& app, Commands& commands) {
  auto paths = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "seal", "Add the checksum to checkpoints written before checksums, in place");
  cmd->add_option("checkpoints", *paths, "Checkpoint files, or run folders (their latest)")
      ->required();
  commands.Set(cmd, [paths] {
    int code = 0;
    for (const auto& p : *paths) code = std::max(code, SealOne(p));
    return code;
  });
}

}  // namespace strider::app
