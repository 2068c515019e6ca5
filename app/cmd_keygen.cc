// strider keygen: a CURVE key pair for a coordinator or a worker.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "proto/curve_keys.h"
#include "run/key_files.h"

namespace strider::app {
namespace {

struct KeygenOptions {
  std::string out;         // PREFIX: writes PREFIX.key and PREFIX.pub
  bool overwrite = false;  // replace existing files
};

int RunKeygen(const KeygenOptions& o) {
  auto keys = proto::GenerateCurveKeyPair();
  if (!keys.ok()) {
    return Fail("keygen", keys.status());
  }
  if (Status s = run::SaveCurveKeyPair(*keys, o.out, o.overwrite); !s.ok()) {
    return Fail("keygen", s);
  }
  std::printf(
      "%s.key  key pair (secret, mode 0600): --curve-secret of the program it belongs to\n"
      "%s.pub  public key %s: give it to the other side (--curve-allow on the "
      "coordinator for a worker, --curve-server-key on the workers for a coordinator)\n",
      o.out.c_str(), o.out.c_str(), keys->public_key.c_str());
  return 0;
}

}  // namespace

void RegisterKeygen(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<KeygenOptions>(
      app, "keygen", "Make a CURVE key pair: PREFIX.key (secret, 0600) and PREFIX.pub (public)",
      RunKeygen);
  cmd->add_option("--out", o->out, "PREFIX of the two files")->required();
  cmd->add_flag("--force", o->overwrite, "Replace existing PREFIX.key / PREFIX.pub");
}

}  // namespace strider::app
