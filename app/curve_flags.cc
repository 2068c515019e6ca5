#include "app/curve_flags.h"

namespace strider::app {

void AddCurveServerFlags(CLI::App* cmd, CurveServerFlags* f) {
  cmd->add_option("--curve-secret", f->secret_file,
                  "CURVE: this server's key pair (PREFIX.key from `strider keygen`); needs "
                  "--curve-allow");
  cmd->add_option("--curve-allow", f->allow,
                  "CURVE: the clients' public keys allowed to connect: a file with one per line, "
                  "or a folder of .pub files");
  cmd->add_flag("--insecure", f->insecure,
                "Allow binding a non-loopback address without CURVE (only on a trusted network)");
}

void AddCurveClientFlags(CLI::App* cmd, CurveClientFlags* f) {
  cmd->add_option("--curve-secret", f->secret_file,
                  "CURVE: this worker's key pair (PREFIX.key from `strider keygen`); needs "
                  "--curve-server-key");
  cmd->add_option("--curve-server-key", f->server_key_file,
                  "CURVE: the server's public key (its PREFIX.pub)");
}

StatusOr<std::optional<proto::CurveServerKeys>> LoadCurveServerKeys(const CurveServerFlags& f) {
  if (f.secret_file.empty() && f.allow.empty()) return std::optional<proto::CurveServerKeys>();
  if (f.secret_file.empty() || f.allow.empty()) {
    return Status::InvalidArgument(
        "CURVE needs both --curve-secret (this server's PREFIX.key) and --curve-allow (the "
        "workers' public keys); make keys with `strider keygen --out PREFIX`");
  }
  proto::CurveServerKeys keys;
  auto own = proto::LoadCurveKeyPair(f.secret_file);
  if (!own.ok()) return own.status().Context("--curve-secret");
  keys.own = *own;
  auto allowed = proto::LoadCurveAllowlist(f.allow);
  if (!allowed.ok()) return allowed.status().Context("--curve-allow");
  keys.allowed = *allowed;
  return std::optional<proto::CurveServerKeys>(std::move(keys));
}

StatusOr<std::optional<proto::CurveClientKeys>> LoadCurveClientKeys(const CurveClientFlags& f) {
  if (f.secret_file.empty() && f.server_key_file.empty()) {
    return std::optional<proto::CurveClientKeys>();
  }
  if (f.secret_file.empty() || f.server_key_file.empty()) {
    return Status::InvalidArgument(
        "CURVE needs both --curve-secret (this worker's PREFIX.key) and --curve-server-key (the "
        "server's PREFIX.pub); make keys with `strider keygen --out PREFIX`");
  }
  proto::CurveClientKeys keys;
  auto own = proto::LoadCurveKeyPair(f.secret_file);
  if (!own.ok()) return own.status().Context("--curve-secret");
  keys.own = *own;
  auto server = proto::LoadCurvePublicKey(f.server_key_file);
  if (!server.ok()) return server.status().Context("--curve-server-key");
  keys.server_public = *server;
  return std::optional<proto::CurveClientKeys>(std::move(keys));
}

}  // namespace strider::app
