#include "run/tensorboard_reader.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "base/str_format.h"
#include "run/tfrecord.h"

namespace strider::run {
namespace {

Status RecordError(const std::string& path, size_t index, size_t offset, const std::string& what) {
  return Status::CorruptData(path + ": record " + std::to_string(index) + " (at byte " +
                             std::to_string(offset) + "): " + what);
}

std::string Hex(uint32_t v) { return StrFormat("0x%08" PRIx32, v); }

}  // namespace

StatusOr<std::vector<tb::Event>> ReadEventFile(const std::string& path) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Status::FileError(ec, "cannot read " + path + ": " + ec.message());
  if (size > kMaxEventFileBytes) {
    return Status::CorruptData(path + ": " + std::to_string(size) + " bytes, over the limit of " +
                               std::to_string(kMaxEventFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError("cannot open " + path);
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<size_t>(in.gcount()) != bytes.size()) {
    return Status::IoError("cannot read " + path + ": short read");
  }
  return ParseEventRecords(bytes, path);
}

StatusOr<std::vector<tb::Event>> ParseEventRecords(std::string_view bytes,
                                                   const std::string& path) {
  if (bytes.size() > kMaxEventFileBytes) {
    return Status::CorruptData(path + ": " + std::to_string(bytes.size()) +
                               " bytes, over the limit of " + std::to_string(kMaxEventFileBytes));
  }
  std::vector<tb::Event> events;
  size_t pos = 0;
  for (size_t index = 0; pos < bytes.size(); ++index) {
    const size_t left = bytes.size() - pos;
    if (left < kTfRecordHeaderBytes) {
      return RecordError(path, index, pos,
                         "truncated header (" + std::to_string(left) + " of " +
                             std::to_string(kTfRecordHeaderBytes) + " bytes)");
    }
    const char* p = bytes.data() + pos;
    const uint64_t length = DecodeFixed64(p);
    const uint32_t length_crc = DecodeFixed32(p + 8);
    const uint32_t want_length_crc = MaskedCrc32c(std::string_view(p, 8));
    if (length_crc != want_length_crc) {
      return RecordError(path, index, pos,
                         "length CRC mismatch (stored " + Hex(length_crc) + ", computed " +
                             Hex(want_length_crc) + ")");
    }
    if (length > kMaxEventRecordBytes) {
      return RecordError(path, index, pos,
                         "length " + std::to_string(length) + " over the limit of " +
                             std::to_string(kMaxEventRecordBytes));
    }
    const size_t n = static_cast<size_t>(length);
    if (left - kTfRecordHeaderBytes < n + kTfRecordFooterBytes) {
      return RecordError(path, index, pos,
                         "truncated: " + std::to_string(n) +
                             " data bytes and a 4-byte CRC "
                             "announced, " +
                             std::to_string(left - kTfRecordHeaderBytes) + " bytes left");
    }
    const std::string_view data(p + kTfRecordHeaderBytes, n);
    const uint32_t data_crc = DecodeFixed32(p + kTfRecordHeaderBytes + n);
    const uint32_t want_data_crc = MaskedCrc32c(data);
    if (data_crc != want_data_crc) {
      return RecordError(
          path, index, pos,
          "data CRC mismatch (stored " + Hex(data_crc) + ", computed " + Hex(want_data_crc) + ")");
    }
    tb::Event e;
    if (!e.ParseFromArray(data.data(), static_cast<int>(data.size()))) {
      return RecordError(path, index, pos, "the data is not an Event");
    }
    events.push_back(std::move(e));
    pos += kTfRecordHeaderBytes + n + kTfRecordFooterBytes;
  }
  return events;
}

}  // namespace strider::run
