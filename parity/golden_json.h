// Reading golden files (SEMANTICS.md's golden/README.md format) without
// exceptions: each line is parsed on its own, and every value is read through
// a Field that knows its file, line and key path. A missing or mistyped value
// records one error naming all three ("f.jsonl:12: key 'obs[3]': expected a
// number, got string") and yields a neutral value, so a bad file makes a
// failed check, never a crash.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/status.h"

namespace strider::parity {

// One non-empty line of a golden file.
struct GoldenLine {
  std::string file;  // the path as given
  int number = 0;    // 1-based line number
  bool parsed = false;
  std::string parse_error;  // when !parsed
  nlohmann::json json;      // when parsed
};

// Reads a golden file one non-empty line at a time, each parsed on its own,
// so that memory does not grow with the file.
class GoldenLineReader {
 public:
  // Fails if the file cannot be opened.
  Status Open(const std::string& path);
  // The next non-empty line; false at the end of the file or on a read error
  // (then status() says which). A line that is not valid JSON has parsed = false.
  bool Next(GoldenLine& line);
  const Status& status() const { return status_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string text_;
  int number_ = 0;
  Status status_;
};

// The input errors of one case, in the order they were found.
class InputErrors {
 public:
  void Add(std::string message) { messages_.push_back(std::move(message)); }
  bool empty() const { return messages_.empty(); }
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

// Typed, non-throwing access to one JSON value of a golden line. An access that
// fails records an error in the InputErrors and returns an invalid Field (or a
// neutral value: 0, false, ""); reading through an invalid Field records
// nothing more, so each root cause is reported once. Borrows the line and the
// errors, which must outlive it.
class Field {
 public:
  // The root object of `line`.
  Field(const GoldenLine& line, InputErrors& errors);

  bool ok() const { return value_ != nullptr; }
  // A required member of an object.
  Field operator[](std::string_view key) const;
  // A required element of an array.
  Field operator[](size_t index) const;
  // Whether an object has `key` with a non-null value; records no error.
  bool Has(std::string_view key) const;
  bool IsNull() const { return ok() && value_->is_null(); }
  bool IsString() const { return ok() && value_->is_string(); }

  // The length of an array (0 and an error if this is not an array).
  size_t Size() const;
  // Size(), recording an error unless it is exactly `n`.
  bool ExpectSize(size_t n) const;

  // Any finite JSON number, as the double strtod gives.
  double F64() const;
  // An f32 field: the double strtod gives, rounded to float (README "Number
  // formats": never compare the double itself); must be finite as a float.
  float F32() const;
  int64_t Int() const;    // a JSON integer
  uint64_t UInt() const;  // a non-negative JSON integer
  bool Bool() const;      // true/false (0/1 integers are accepted too)
  std::string Str() const;

  // "file:line: key 'path'", for messages about this value.
  std::string Where() const;
  const std::string& path() const { return path_; }
  const GoldenLine& line() const { return *line_; }

  // The number of input errors recorded so far (through any Field of the case):
  // a conversion succeeded if it did not change.
  size_t error_count() const { return errors_->messages().size(); }

  // Records "Where(): what" as an input error.
  void Error(std::string_view what) const;

 private:
  Field(const GoldenLine* line, InputErrors* errors, const nlohmann::json* value, std::string path)
      : line_(line), errors_(errors), value_(value), path_(std::move(path)) {}
  Field Invalid(std::string path) const { return Field(line_, errors_, nullptr, std::move(path)); }

  const GoldenLine* line_;
  InputErrors* errors_;
  const nlohmann::json* value_;  // nullptr once an access failed
  std::string path_;
};

}  // namespace strider::parity
