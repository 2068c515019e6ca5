// `strider relay`: many workers over one connection to a coordinator
// (relay/relay.h).
#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "app/curve_flags.h"
#include "app/exit_codes.h"
#include "app/stop_signals.h"
#include "relay/relay.h"

namespace strider::app {
namespace {

struct RelayFlags {
  relay::RelayOptions options;
  CurveServerFlags front;       // --curve-secret, --curve-allow, --insecure
  std::string server_key_file;  // --curve-server-key: the coordinator's PREFIX.pub
};

int RunRelayCommand(RelayFlags& f) {
  auto fail = [](const Status& s) { return Fail("relay", s); };
  // One key pair, this relay's, serves both sides: the workers' (with
  // --curve-allow) and the coordinator's (with --curve-server-key).
  if (!f.front.secret_file.empty() && f.front.allow.empty() && f.server_key_file.empty()) {
    return fail(Status::InvalidArgument(
        "--curve-secret needs --curve-allow (CURVE with the workers) and/or --curve-server-key "
        "(CURVE with the coordinator)"));
  }
  if (!f.front.allow.empty()) {
    auto keys = LoadCurveServerKeys(f.front);
    if (!keys.ok()) return fail(keys.status());
    f.options.front.curve = *keys;
  }
  f.options.front.insecure = f.front.insecure;
  if (!f.server_key_file.empty()) {
    auto keys = LoadCurveClientKeys({f.front.secret_file, f.server_key_file});
    if (!keys.ok()) return fail(keys.status());
    f.options.upstream_curve = *keys;
  }
  return relay::RunRelay(f.options, WatchStopSignals());
}

}  // namespace

void RegisterRelay(CLI::App& app, Commands& commands) {
  auto f = std::make_shared<RelayFlags>();
  f->options.front.bind = "tcp://127.0.0.1:5555";
  CLI::App* cmd = app.add_subcommand(
      "relay",
      "Carry many workers over one connection to a coordinator (its --relay-bind endpoint): "
      "workers --connect to the relay as to a coordinator");
  cmd->add_option("--connect", f->options.connect,
                  "The coordinator's relay endpoint (its --relay-bind; its run folder's "
                  "relay-endpoint)")
      ->required();
  cmd->add_option("--bind", f->options.front.bind,
                  "The endpoint workers connect to (a non-loopback one needs CURVE or --insecure)");
  cmd->add_option("--endpoint-file", f->options.endpoint_file,
                  "Write the bound endpoint here (with --bind port *: the port picked)");
  cmd->add_option("--heartbeat-ms", f->options.front.heartbeat_ms,
                  "The run's heartbeat, for the workers' TCP keepalive")
      ->check(CLI::Range(10, 600000));
  AddCurveServerFlags(cmd, &f->front);
  cmd->add_option("--curve-server-key", f->server_key_file,
                  "CURVE with the coordinator: its public key (PREFIX.pub); this relay's "
                  "--curve-secret must be on its --curve-allow list");
  commands.Set(cmd, [f] { return RunRelayCommand(*f); });
}

}  // namespace strider::app
