// TFRecord framing, the container of TensorBoard event files. A record is
//   uint64 length (little-endian)
//   uint32 masked_crc32c(the 8 length bytes)  (little-endian)
//   data (length bytes)
//   uint32 masked_crc32c(data)                 (little-endian)
// where masked(crc) = ((crc >> 15) | (crc << 17)) + 0xa282ead8 in uint32
// arithmetic and crc32c is the Castagnoli CRC (iSCSI, RFC 3720), computed by
// Intel's ISA-L (Debian's libisal-dev).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace strider::run {

inline constexpr size_t kTfRecordHeaderBytes = 12;  // length + its CRC
inline constexpr size_t kTfRecordFooterBytes = 4;   // the data's CRC

// The standard CRC32C of `data` (crc32c("123456789") == 0xe3069283).
uint32_t Crc32c(std::string_view data);

// Clears the upper halves of the vector registers (x86-64 with AVX:
// vzeroupper; elsewhere nothing). Crc32c calls it after ISA-L, whose vector
// routines leave them in use and so slow every later SSE instruction of the
// calling thread.
void ClearUpperVectorState();

// TFRecord's mask of a CRC, so that a CRC of data holding CRCs stays strong.
inline uint32_t MaskCrc(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + 0xa282ead8u; }
inline uint32_t MaskedCrc32c(std::string_view data) { return MaskCrc(Crc32c(data)); }

// Little-endian fixed-width integers, as the framing stores them.
void AppendFixed32(std::string* out, uint32_t v);
void AppendFixed64(std::string* out, uint64_t v);
uint32_t DecodeFixed32(const char* p);
uint64_t DecodeFixed64(const char* p);

// The whole framed record of `data`.
std::string FrameTfRecord(std::string_view data);

}  // namespace strider::run
