#include "run/tfrecord.h"

#include <isa-l/crc.h>

#include <algorithm>
#include <climits>

namespace strider::run {

uint32_t Crc32c(std::string_view data) {
  // ISA-L's crc32_iscsi neither inverts its input state nor its result: the
  // standard CRC32C starts from ~0 and inverts at the end. It takes an int
  // length, so longer data goes through in chunks.
  uint32_t state = 0xffffffffu;
  auto* p = reinterpret_cast<unsigned char*>(const_cast<char*>(data.data()));
  size_t left = data.size();
  while (left > 0) {
    const size_t n = std::min<size_t>(left, INT_MAX / 2);
    state = crc32_iscsi(p, static_cast<int>(n), state);
    p += n;
    left -= n;
  }
  ClearUpperVectorState();
  return ~state;
}

void ClearUpperVectorState() {
#if defined(__x86_64__)
  // ISA-L's AVX-512 and AVX2 CRC routines return without vzeroupper, leaving
  // the upper halves of the vector registers in use; every SSE instruction
  // this thread runs afterwards then pays a transition penalty (measured: the
  // A3C server's RMSProp step 5x slower after its first checkpoint, the ES
  // coordinator's update 8 % slower after its first TensorBoard record).
  // vzeroupper keeps the low 128 bits, which is all this program's code uses.
  if (__builtin_cpu_supports("avx")) asm volatile("vzeroupper");
#endif
}

void AppendFixed32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void AppendFixed64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint32_t DecodeFixed32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

uint64_t DecodeFixed64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

std::string FrameTfRecord(std::string_view data) {
  std::string out;
  out.reserve(kTfRecordHeaderBytes + data.size() + kTfRecordFooterBytes);
  AppendFixed64(&out, data.size());
  AppendFixed32(&out, MaskedCrc32c(out));
  out.append(data);
  AppendFixed32(&out, MaskedCrc32c(data));
  return out;
}

}  // namespace strider::run
