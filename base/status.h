// Status and StatusOr<T>: the result of any operation that can fail on bad
// input (an action holding NaN, a malformed file, a hostile network message).
// Programmer errors are asserts; everything a user or a peer can cause is a
// Status whose message names what was wrong and, where possible, what to do,
// and whose code says what kind of failure it is (for callers that act on
// the kind: a server counts a refused message by it, a command picks its
// exit code by it).
#pragma once

#include <cassert>
#include <cerrno>
#include <cstring>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <variant>

namespace strider {

enum class StatusCode : int {
  kOk = 0,
  kInvalidArgument,  // a config key, a flag or a value out of range or inconsistent
  kCorruptData,      // bytes that do not decode, fail a checksum or contradict themselves
  kIoError,          // a file could not be created, written, flushed or renamed
  kNotFound,         // a file, folder or checkpoint that is not there
  kUnavailable,      // what the job needs is taken or absent: a port in use, no ffmpeg
  // A message a peer sent that the receiver refuses. Which kind of refusal
  // is the Status's detail(): the wire layer owns those kinds (proto::Reject,
  // proto/codec.h), so this layer knows only that there is one.
  kRefused,
};

class Status {
 public:
  Status() = default;  // OK
  static Status Ok() { return Status(); }
  // An error of `code` (not kOk).
  static Status Error(StatusCode code, std::string message) {
    assert(code != StatusCode::kOk);
    return Status(code, std::move(message));
  }
  // An error of a caller's input: a flag, a config key or value.
  static Status InvalidArgument(std::string message) {
    return Status(StatusCode::kInvalidArgument, std::move(message));
  }
  static Status CorruptData(std::string message) {
    return Status(StatusCode::kCorruptData, std::move(message));
  }
  static Status IoError(std::string message) {
    return Status(StatusCode::kIoError, std::move(message));
  }
  static Status NotFound(std::string message) {
    return Status(StatusCode::kNotFound, std::move(message));
  }
  static Status Unavailable(std::string message) {
    return Status(StatusCode::kUnavailable, std::move(message));
  }
  // A refused message; `detail` is the refusal's kind in the refusing
  // layer's own numbering (proto::Rejected makes these).
  static Status Refused(int detail, std::string message) {
    return Status(StatusCode::kRefused, std::move(message), detail);
  }
  // The failure of a file operation by its system error: kNotFound when
  // the file or a folder on its path is not there (ENOENT), else kIoError.
  static Status FileError(std::error_code ec, std::string message) {
    const bool missing = ec == std::errc::no_such_file_or_directory;
    return Status(missing ? StatusCode::kNotFound : StatusCode::kIoError, std::move(message));
  }
  static Status FileError(int err, std::string message) {
    return FileError(std::error_code(err, std::generic_category()), std::move(message));
  }
  // A system call on `path` that failed with errno (read here, so call it
  // straight after the call): "what path: <the system's reason>", of the
  // kind FileError gives.
  static Status FromErrno(const std::string& what, const std::string& path) {
    const int err = errno;
    return FileError(err, what + " " + path + ": " + std::strerror(err));
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  // A kRefused error's kind (see Refused); 0 for every other code.
  int detail() const { return detail_; }
  // The error's message; empty for OK.
  const std::string& message() const { return message_; }
  // The same error with `what` in front ("what: message"); OK stays OK.
  Status Context(const std::string& what) const {
    return ok() ? *this : Status(code_, what + ": " + message_, detail_);
  }

 private:
  Status(StatusCode code, std::string message, int detail = 0)
      : code_(code), detail_(detail), message_(std::move(message)) {}
  StatusCode code_ = StatusCode::kOk;
  int detail_ = 0;
  std::string message_;
};

template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  StatusOr(Status status) : v_(std::move(status)) { assert(!std::get<Status>(v_).ok()); }

  bool ok() const { return std::holds_alternative<T>(v_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace strider
