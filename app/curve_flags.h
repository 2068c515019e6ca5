// The --curve-* flags of every strider server and client (ES coordinator and
// worker now, A3C's parameter server and worker alike), parsed once into the
// keys proto/security.h takes:
//
//   CurveServerFlags f;  AddCurveServerFlags(cmd, &f);          // at registration
//   auto keys = LoadCurveServerKeys(f);                          // in the callback
//   if (!keys.ok()) { print keys.status().message(); exit 2 }
//   options.curve = *keys;  options.insecure = f.insecure;       // nullopt: CURVE off
//
// and the same with CurveClientFlags / AddCurveClientFlags / LoadCurveClientKeys.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "base/status.h"
#include "proto/curve_keys.h"

namespace strider::app {

struct CurveServerFlags {
  std::string secret_file;  // --curve-secret: the server's PREFIX.key
  std::string allow;        // --curve-allow: file of public keys, or folder of *.pub
  bool insecure = false;    // --insecure: allow a non-loopback bind without CURVE
};

struct CurveClientFlags {
  std::string secret_file;      // --curve-secret: this client's PREFIX.key
  std::string server_key_file;  // --curve-server-key: the server's PREFIX.pub
};

void AddCurveServerFlags(CLI::App* cmd, CurveServerFlags* flags);
void AddCurveClientFlags(CLI::App* cmd, CurveClientFlags* flags);

// The keys the flags name, read and validated; nullopt when no --curve-* flag
// is given. Giving only one of a pair is an error.
StatusOr<std::optional<proto::CurveServerKeys>> LoadCurveServerKeys(const CurveServerFlags& flags);
StatusOr<std::optional<proto::CurveClientKeys>> LoadCurveClientKeys(const CurveClientFlags& flags);

}  // namespace strider::app
