// A checkpoint file's envelope: the serialized checkpoint message behind a
// header that says what the file is and carries a checksum of it all.
//
//   offset  size  field
//   0       8     magic "\x89STRDCK\n" (its first byte can never become the
//                 0x08 an old, bare checkpoint starts with by one bit flip)
//   8       4     envelope version, uint32 little-endian (1)
//   12      8     message length in bytes, uint64 little-endian
//   20      4     CRC32C (Castagnoli, ISA-L) of bytes 0..19 and the message,
//                 uint32 little-endian
//   24      ...   the message (EsCheckpoint or A3cCheckpoint)
//
// CRC32C detects every error of up to 32 consecutive bits, so any single
// flipped bit in the file, anywhere, makes Unseal refuse it. Files written
// before checksums (a bare message, whose first byte is 0x08: field 1,
// format_version) are still read, marked unchecked.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "base/status.h"

namespace strider::run {

inline constexpr char kCheckpointMagic[] = "\x89STRDCK\n";  // 8 bytes
inline constexpr size_t kCheckpointHeaderBytes = 24;
inline constexpr uint32_t kCheckpointEnvelopeVersion = 1;

// The file's bytes for a serialized checkpoint message.
std::string SealCheckpoint(std::string_view message);

struct UnsealedCheckpoint {
  std::string_view message;  // points into the file's bytes
  bool checksummed = true;   // false: an old file without a checksum
};
// The message inside a checkpoint file's bytes, after checking the magic,
// the version, the length and the checksum; `name` labels the errors.
StatusOr<UnsealedCheckpoint> UnsealCheckpoint(std::string_view file, const std::string& name);

}  // namespace strider::run
