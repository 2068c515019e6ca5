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

namespace {

// CURVE keys from a pair of flags: off when neither is given, refused when one
// is; else this `side`'s key pair from --curve-secret and the other side's
// key(s), `peer_what`, from `peer_file` (flag `peer_flag`) by `load_peer`.
template <typename Keys, typename Peer>
StatusOr<std::optional<Keys>> LoadCurveKeys(const std::string& secret_file, const char* side,
                                            const std::string& peer_file, const char* peer_flag,
                                            const char* peer_what,
                                            StatusOr<Peer> (*load_peer)(const std::string&),
                                            Peer Keys::*peer) {
  if (secret_file.empty() && peer_file.empty()) return std::optional<Keys>();
  if (secret_file.empty() || peer_file.empty()) {
    return Status::InvalidArgument(std::string("CURVE needs both --curve-secret (this ") + side +
                                   "'s PREFIX.key) and " + peer_flag + " (" + peer_what +
                                   "); make keys with `strider keygen --out PREFIX`");
  }
  Keys keys;
  auto own = proto::LoadCurveKeyPair(secret_file);
  if (!own.ok()) return own.status().Context("--curve-secret");
  keys.own = *own;
  auto other = load_peer(peer_file);
  if (!other.ok()) return other.status().Context(peer_flag);
  keys.*peer = *other;
  return std::optional<Keys>(std::move(keys));
}

}  // namespace

StatusOr<std::optional<proto::CurveServerKeys>> LoadCurveServerKeys(const CurveServerFlags& f) {
  return LoadCurveKeys(f.secret_file, "server", f.allow, "--curve-allow",
                       "the workers' public keys", proto::LoadCurveAllowlist,
                       &proto::CurveServerKeys::allowed);
}

StatusOr<std::optional<proto::CurveClientKeys>> LoadCurveClientKeys(const CurveClientFlags& f) {
  return LoadCurveKeys(f.secret_file, "worker", f.server_key_file, "--curve-server-key",
                       "the server's PREFIX.pub", proto::LoadCurvePublicKey,
                       &proto::CurveClientKeys::server_public);
}

}  // namespace strider::app
