// ZeroMQ CURVE keys as text files, read with size limits and validated.
//
// A key is 32 bytes written as 40 Z85 characters (ZeroMQ's RFC 32 alphabet).
// Two file formats, both text where a line starting with '#' is a comment
// ('#' is also a Z85 character, so a comment after a key needs white space
// before it):
//
//   PREFIX.key (the key pair, secret; mode 0600, refused if group or others
//   may read it):
//       # strider CURVE key pair. SECRET: ...
//       public-key = <40 Z85 characters>
//       secret-key = <40 Z85 characters>
//   PREFIX.pub (the public key alone; safe to copy anywhere):
//       # strider CURVE public key ...
//       <40 Z85 characters>
//
// An allowlist is a file of public keys, one per line (a key may be followed
// by a '#' comment; a .pub file is an allowlist of one), or a folder whose
// *.pub files each hold one key. `strider keygen --out PREFIX` writes both
// files (run/key_files.h). Nothing here logs or aborts: every failure is a Status naming the
// file, the line and what to do.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
#include "config/size_limits.h"

namespace strider::proto {

inline constexpr size_t kCurveKeyZ85Chars = 40;
// config/size_limits.h
inline constexpr size_t kMaxKeyFileBytes = config::kMaxKeyFileBytes;
inline constexpr size_t kMaxAllowlistBytes = config::kMaxAllowlistBytes;
inline constexpr size_t kMaxAllowlistKeys = config::kMaxAllowlistKeys;

struct CurveKeyPair {
  std::string public_key;  // 40 Z85 characters
  std::string secret_key;  // 40 Z85 characters
  bool operator==(const CurveKeyPair&) const = default;
};

// What a CURVE server needs: its own key pair and the clients it accepts.
struct CurveServerKeys {
  CurveKeyPair own;
  std::vector<std::string> allowed;  // clients' public keys, Z85, no duplicates
};

// What a CURVE client needs: its own key pair and the server's public key.
struct CurveClientKeys {
  CurveKeyPair own;
  std::string server_public;  // Z85
};

// A fresh key pair from libsodium's random source (through libzmq).
StatusOr<CurveKeyPair> GenerateCurveKeyPair();

// OK if `key` is 40 Z85 characters that decode to 32 bytes; `what` names it
// in the error ("line 3 of workers.txt").
Status ValidateZ85Key(std::string_view key, std::string_view what);

// The public key that belongs to a secret key (both Z85).
StatusOr<std::string> PublicKeyOf(std::string_view secret_z85);

// Text of the two files (what run::SaveCurveKeyPair, run/key_files.h, writes).
std::string KeyPairFileText(const CurveKeyPair& keys);
std::string PublicKeyFileText(const std::string& public_key);

// Reads a PREFIX.key file: both keys valid, the public one derived from the
// secret one, the file not readable by group or others.
StatusOr<CurveKeyPair> LoadCurveKeyPair(const std::string& path);

// Reads a file holding exactly one public key (a .pub file).
StatusOr<std::string> LoadCurvePublicKey(const std::string& path);

// Reads an allowlist: a file of keys, one per line, or a folder of *.pub files
// (other files in it are ignored). At least one key; duplicates are merged.
StatusOr<std::vector<std::string>> LoadCurveAllowlist(const std::string& file_or_dir);

// Parses allowlist text (the file form); `name` labels the errors.
StatusOr<std::vector<std::string>> ParseCurveAllowlist(std::string_view text,
                                                       const std::string& name);

// Parses key pair text (the .key form); `name` labels the errors.
StatusOr<CurveKeyPair> ParseCurveKeyPair(std::string_view text, const std::string& name);

}  // namespace strider::proto
