#include "run/checkpoint_file.h"

#include <cstdio>
#include <cstring>

#include "base/str_format.h"
#include "run/tfrecord.h"

namespace strider::run {
namespace {

constexpr size_t kMagicBytes = 8;
constexpr size_t kCrcOffset = 20;

uint32_t Checksum(std::string_view header, std::string_view message) {
  std::string covered(header.substr(0, kCrcOffset));
  covered.append(message);
  return Crc32c(covered);
}

// Bits in which the file's first 8 bytes differ from the magic.
int MagicDistance(std::string_view file) {
  int bits = 0;
  for (size_t k = 0; k < kMagicBytes; ++k) {
    bits += __builtin_popcount(static_cast<unsigned char>(file[k] ^ kCheckpointMagic[k]));
  }
  return bits;
}

std::string Hex(uint32_t v) { return StrFormat("%08x", v); }

}  // namespace

std::string SealCheckpoint(std::string_view message) {
  std::string out(kCheckpointMagic, kMagicBytes);
  AppendFixed32(&out, kCheckpointEnvelopeVersion);
  AppendFixed64(&out, message.size());
  AppendFixed32(&out, Checksum(out, message));
  out.append(message);
  return out;
}

StatusOr<UnsealedCheckpoint> UnsealCheckpoint(std::string_view file, const std::string& name) {
  if (!file.empty() && file[0] == '\x08') return UnsealedCheckpoint{file, false};
  auto damaged = [&](const std::string& what) {
    return Status::CorruptData("checkpoint " + name + " is damaged: " + what +
                               "; it cannot be used. Take an earlier checkpoint of the run (its "
                               "checkpoints/ folder keeps one per save)");
  };
  if (file.size() < kCheckpointHeaderBytes ||
      std::memcmp(file.data(), kCheckpointMagic, kMagicBytes) != 0) {
    if (file.size() >= kMagicBytes && MagicDistance(file) <= 4) {
      return damaged("its header's magic bytes are wrong");
    }
    return Status::CorruptData("checkpoint " + name +
                               " is not a strider checkpoint (no checkpoint header; truncated, or "
                               "another kind of file)");
  }
  const uint32_t version = DecodeFixed32(file.data() + kMagicBytes);
  const uint64_t length = DecodeFixed64(file.data() + 12);
  const uint32_t stored = DecodeFixed32(file.data() + kCrcOffset);
  const std::string_view message = file.substr(kCheckpointHeaderBytes);
  if (version != kCheckpointEnvelopeVersion) {
    // A future version, or a damaged one: the checksum tells which.
    if (Checksum(file, message) == stored) {
      return Status::CorruptData("checkpoint " + name + " has envelope version " +
                                 std::to_string(version) + "; this build reads " +
                                 std::to_string(kCheckpointEnvelopeVersion) +
                                 ": read it with the strider that wrote it");
    }
    return damaged("its header's version field does not match its checksum");
  }
  if (length != message.size()) {
    return damaged("it should hold " + std::to_string(length) + " bytes after its header and " +
                   "holds " + std::to_string(message.size()) + " (truncated, or its length field " +
                   "is wrong)");
  }
  const uint32_t computed = Checksum(file, message);
  if (computed != stored) {
    return damaged("its CRC32C checksum is " + Hex(stored) + ", its contents give " +
                   Hex(computed));
  }
  return UnsealedCheckpoint{message, true};
}

}  // namespace strider::run
