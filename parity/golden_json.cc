#include "parity/golden_json.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace strider::parity {

Status GoldenLineReader::Open(const std::string& path) {
  path_ = path;
  in_.open(path, std::ios::binary);
  if (!in_) status_ = Status::FileError(errno, path + ": cannot open: " + std::strerror(errno));
  return status_;
}

bool GoldenLineReader::Next(GoldenLine& line) {
  if (!status_.ok()) return false;
  while (std::getline(in_, text_)) {
    ++number_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    if (text_.find_first_not_of(" \t") == std::string::npos) continue;
    line = GoldenLine{};
    line.file = path_;
    line.number = number_;
    // The one place an exception may arise: caught here, at the edge.
    try {
      line.json = nlohmann::json::parse(text_);
      line.parsed = true;
    } catch (const nlohmann::json::exception& e) {
      line.parse_error = std::string("not valid JSON: ") + e.what();
    }
    return true;
  }
  if (in_.bad()) {
    status_ = Status::IoError(path_ + ": read error after line " + std::to_string(number_));
  }
  return false;
}

Field::Field(const GoldenLine& line, InputErrors& errors)
    : line_(&line), errors_(&errors), value_(line.parsed ? &line.json : nullptr), path_() {
  if (!line.parsed) Error(line.parse_error);
}

std::string Field::Where() const {
  std::string w = line_->file + ":" + std::to_string(line_->number);
  if (!path_.empty()) w += ": key '" + path_ + "'";
  return w;
}

void Field::Error(std::string_view what) const { errors_->Add(Where() + ": " + std::string(what)); }

float Field::F32() const {
  const double v = F64();
  if (!ok()) return 0;
  if (!std::isfinite(static_cast<float>(v))) {
    Error("not a finite float32 (" + value_->dump() + ")");
    return 0;
  }
  return static_cast<float>(v);
}

Field Field::operator[](std::string_view key) const {
  std::string path = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  if (!ok()) return Invalid(std::move(path));
  if (!value_->is_object()) {
    Error(std::string("expected an object with key '") + std::string(key) + "', got " +
          value_->type_name());
    return Invalid(std::move(path));
  }
  const auto it = value_->find(key);
  if (it == value_->end()) {
    Field missing = Invalid(std::move(path));
    missing.Error("missing");
    return missing;
  }
  return Field(line_, errors_, &*it, std::move(path));
}

Field Field::operator[](size_t index) const {
  std::string path = path_ + "[" + std::to_string(index) + "]";
  if (!ok()) return Invalid(std::move(path));
  if (!value_->is_array()) {
    Error(std::string("expected an array, got ") + value_->type_name());
    return Invalid(std::move(path));
  }
  if (index >= value_->size()) {
    Field missing = Invalid(std::move(path));
    missing.Error("missing (the array has " + std::to_string(value_->size()) + " elements)");
    return missing;
  }
  return Field(line_, errors_, &(*value_)[index], std::move(path));
}

bool Field::Has(std::string_view key) const {
  if (!ok() || !value_->is_object()) return false;
  const auto it = value_->find(key);
  return it != value_->end() && !it->is_null();
}

size_t Field::Size() const {
  if (!ok()) return 0;
  if (!value_->is_array()) {
    Error(std::string("expected an array, got ") + value_->type_name());
    return 0;
  }
  return value_->size();
}

bool Field::ExpectSize(size_t n) const {
  if (!ok()) return false;
  const size_t size = Size();
  if (!value_->is_array()) return false;
  if (size != n) {
    Error("expected " + std::to_string(n) + " elements, got " + std::to_string(size));
    return false;
  }
  return true;
}

double Field::F64() const {
  if (!ok()) return 0;
  if (!value_->is_number()) {
    Error(std::string("expected a number, got ") + value_->type_name());
    return 0;
  }
  const double v = value_->get<double>();
  if (!std::isfinite(v)) {
    Error("not a finite number (" + value_->dump() + ")");
    return 0;
  }
  return v;
}

int64_t Field::Int() const {
  if (!ok()) return 0;
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      Error("integer out of range");
      return 0;
    }
    return static_cast<int64_t>(u);
  }
  if (!value_->is_number_integer()) {
    Error(std::string("expected an integer, got ") + value_->type_name());
    return 0;
  }
  return value_->get<int64_t>();
}

uint64_t Field::UInt() const {
  if (!ok()) return 0;
  if (value_->is_number_unsigned()) return value_->get<uint64_t>();
  if (value_->is_number_integer()) {
    Error("expected a non-negative integer, got " + std::to_string(value_->get<int64_t>()));
    return 0;
  }
  Error(std::string("expected an integer, got ") + value_->type_name());
  return 0;
}

bool Field::Bool() const {
  if (!ok()) return false;
  if (value_->is_boolean()) return value_->get<bool>();
  if (value_->is_number_integer()) {
    const auto v = value_->get<int64_t>();
    if (v == 0 || v == 1) return v == 1;
  }
  Error(std::string("expected true or false, got ") + value_->dump());
  return false;
}

std::string Field::Str() const {
  if (!ok()) return {};
  if (!value_->is_string()) {
    Error(std::string("expected a string, got ") + value_->type_name());
    return {};
  }
  return value_->get<std::string>();
}

}  // namespace strider::parity
