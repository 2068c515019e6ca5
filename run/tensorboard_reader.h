// Reads a TensorBoard event file back (for tests and tools): every record's
// framing is checked (run/tfrecord.h) and every Event decoded.
//
// Contract: returns all the Events in file order, or an error that names the
// first bad record by index (0 = the file_version record) and byte offset:
// a truncated header, data or footer, a length over kMaxEventRecordBytes, a
// length or data CRC mismatch, or data that is not an Event. A file over
// kMaxEventFileBytes is refused before it is read. Never crashes or throws on
// a truncated or garbage file. (TensorBoard itself ignores a torn final
// record; this reader is strict and reports it.)
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
#include "config/size_limits.h"
#include "proto/tensorboard.pb.h"

namespace strider::run {

// config/size_limits.h
inline constexpr size_t kMaxEventRecordBytes = config::kMaxEventRecordBytes;
inline constexpr size_t kMaxEventFileBytes = config::kMaxEventFileBytes;

StatusOr<std::vector<tb::Event>> ReadEventFile(const std::string& path);
// The same on a file's bytes; `name` labels the errors.
StatusOr<std::vector<tb::Event>> ParseEventRecords(std::string_view bytes, const std::string& name);

}  // namespace strider::run
