#include "proto/curve_keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include <zmq.h>

namespace strider::proto {
namespace {

namespace fs = std::filesystem;

constexpr char kHowToMake[] = "make key files with `strider keygen --out PREFIX`";

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// The line trimmed; empty for a comment line. ('#' is also a Z85 character,
// so a comment starts a line or follows a key after white space.)
std::string_view Content(std::string_view line) {
  line = Trim(line);
  return !line.empty() && line.front() == '#' ? std::string_view() : line;
}

// Calls f(line_number, content) for every non-empty line; stops at an error.
template <typename F>
Status ForEachLine(std::string_view text, const std::string& name, F f) {
  if (text.find('\0') != std::string_view::npos) {
    return Status::CorruptData(name + " is not a text file (it holds a NUL byte); " + kHowToMake);
  }
  int number = 0;
  while (!text.empty()) {
    const size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++number;
    if (const std::string_view c = Content(line); !c.empty()) {
      if (Status s = f(number, c); !s.ok()) return s;
    }
  }
  return Status::Ok();
}

// Reads a whole file of at most `limit` bytes.
StatusOr<std::string> ReadSmallFile(const std::string& path, size_t limit, struct stat* st) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::FromErrno("cannot open", path);
  if (::fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
    ::close(fd);
    return Status::InvalidArgument(path + " is not a regular file; " + kHowToMake);
  }
  if (static_cast<size_t>(st->st_size) > limit) {
    ::close(fd);
    return Status::InvalidArgument(path + " is " + std::to_string(st->st_size) +
                                   " bytes, over the limit of " + std::to_string(limit) +
                                   " for a key file; is it the right file?");
  }
  std::string out(limit + 1, '\0');
  size_t got = 0;
  while (got <= limit) {
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const Status s = Status::FromErrno("cannot read", path);
      ::close(fd);
      return s;
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  if (got > limit)
    return Status::CorruptData(path + " grew over " + std::to_string(limit) + " bytes");
  out.resize(got);
  return out;
}

}  // namespace

Status ValidateZ85Key(std::string_view key, std::string_view what) {
  const std::string w(what);
  if (key.size() != kCurveKeyZ85Chars) {
    return Status::CorruptData(w + ": a CURVE key is 40 Z85 characters, this is " +
                               std::to_string(key.size()) + "; " + kHowToMake);
  }
  static constexpr std::string_view kZ85 =
      "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.-:+=^!/*?&<>()[]{}@%$#";
  for (size_t i = 0; i < key.size(); ++i) {
    if (kZ85.find(key[i]) == std::string_view::npos) {
      return Status::CorruptData(w + ": character " + std::to_string(i + 1) +
                                 " is not in the Z85 alphabet; " + kHowToMake);
    }
  }
  uint8_t bytes[32];
  const std::string z(key);
  if (zmq_z85_decode(bytes, z.c_str()) == nullptr) {
    return Status::CorruptData(w + ": not a valid Z85 key (a group of 5 overflows); " + kHowToMake);
  }
  return Status::Ok();
}

StatusOr<CurveKeyPair> GenerateCurveKeyPair() {
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0) {
    return Status::IoError(std::string("cannot make a CURVE key pair: ") +
                           zmq_strerror(zmq_errno()) + " (is libzmq built with libsodium?)");
  }
  return CurveKeyPair{pub, sec};
}

StatusOr<std::string> PublicKeyOf(std::string_view secret_z85) {
  if (Status s = ValidateZ85Key(secret_z85, "secret key"); !s.ok()) return s;
  char pub[41];
  const std::string sec(secret_z85);
  if (zmq_curve_public(pub, sec.c_str()) != 0) {
    return Status::IoError(std::string("cannot derive a public key: ") + zmq_strerror(zmq_errno()));
  }
  return std::string(pub);
}

std::string KeyPairFileText(const CurveKeyPair& keys) {
  return "# strider CURVE key pair (ZeroMQ Z85). SECRET: keep this file private (mode 0600);\n"
         "# give the .pub file to the other side.\n"
         "public-key = " +
         keys.public_key + "\nsecret-key = " + keys.secret_key + "\n";
}

std::string PublicKeyFileText(const std::string& public_key) {
  return "# strider CURVE public key (ZeroMQ Z85)\n" + public_key + "\n";
}

StatusOr<CurveKeyPair> ParseCurveKeyPair(std::string_view text, const std::string& name) {
  CurveKeyPair k;
  Status s = ForEachLine(text, name, [&](int n, std::string_view c) -> Status {
    const std::string where = name + " line " + std::to_string(n);
    const size_t eq = c.find('=');
    if (eq == std::string_view::npos) {
      return Status::CorruptData(where + ": expected `public-key = ...` or `secret-key = ...`; " +
                                 kHowToMake);
    }
    const std::string_view key = Trim(c.substr(0, eq));
    const std::string_view value = Trim(c.substr(eq + 1));
    std::string* field = key == "public-key"   ? &k.public_key
                         : key == "secret-key" ? &k.secret_key
                                               : nullptr;
    if (field == nullptr) {
      return Status::CorruptData(where + ": unknown name `" + std::string(key.substr(0, 40)) +
                                 "` (only public-key and secret-key)");
    }
    if (!field->empty())
      return Status::CorruptData(where + ": " + std::string(key) + " given twice");
    if (Status v = ValidateZ85Key(value, where); !v.ok()) return v;
    *field = std::string(value);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (k.secret_key.empty()) {
    return Status::InvalidArgument(name +
                                   " holds no secret-key (is it a .pub file? pass the .key file)");
  }
  auto derived = PublicKeyOf(k.secret_key);
  if (!derived.ok()) return derived.status().Context(name);
  if (k.public_key.empty()) k.public_key = *derived;
  if (k.public_key != *derived) {
    return Status::CorruptData(name + ": its public-key does not belong to its secret-key; " +
                               kHowToMake);
  }
  return k;
}

StatusOr<CurveKeyPair> LoadCurveKeyPair(const std::string& path) {
  struct stat st {};
  auto text = ReadSmallFile(path, kMaxKeyFileBytes, &st);
  if (!text.ok()) return text.status();
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return Status::InvalidArgument(path +
                                   " holds a secret key but group or others may access it (mode " +
                                   mode + "): run chmod 600 " + path);
  }
  return ParseCurveKeyPair(*text, path);
}

StatusOr<std::vector<std::string>> ParseCurveAllowlist(std::string_view text,
                                                       const std::string& name) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  Status s = ForEachLine(text, name, [&](int n, std::string_view c) -> Status {
    const std::string where = name + " line " + std::to_string(n);
    const std::string_view key = c.substr(0, c.find_first_of(" \t"));
    const std::string_view rest = Trim(c.substr(key.size()));
    if (key == "public-key" || key == "secret-key") {
      return Status::CorruptData(where +
                                 ": looks like a key pair (.key) file; list public keys "
                                 "(.pub files) only, and never copy a secret key");
    }
    if (!rest.empty() && rest.front() != '#') {
      return Status::CorruptData(where + ": one key per line (a comment after it starts with #)");
    }
    if (Status v = ValidateZ85Key(key, where); !v.ok()) return v;
    if (keys.size() >= kMaxAllowlistKeys) {
      return Status::CorruptData(name + ": more than " + std::to_string(kMaxAllowlistKeys) +
                                 " keys");
    }
    if (seen.insert(std::string(key)).second) keys.emplace_back(key);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (keys.empty()) {
    return Status::CorruptData(name +
                               " lists no public key: no worker could connect; add the workers' "
                               ".pub files");
  }
  return keys;
}

StatusOr<std::string> LoadCurvePublicKey(const std::string& path) {
  struct stat st {};
  auto text = ReadSmallFile(path, kMaxKeyFileBytes, &st);
  if (!text.ok()) return text.status();
  auto keys = ParseCurveAllowlist(*text, path);
  if (!keys.ok()) return keys.status();
  if (keys->size() != 1) {
    return Status::InvalidArgument(path + " holds " + std::to_string(keys->size()) +
                                   " keys; a public key file holds one");
  }
  return keys->front();
}

StatusOr<std::vector<std::string>> LoadCurveAllowlist(const std::string& file_or_dir) {
  std::error_code ec;
  if (!fs::is_directory(file_or_dir, ec)) {
    struct stat st {};
    auto text = ReadSmallFile(file_or_dir, kMaxAllowlistBytes, &st);
    if (!text.ok()) return text.status();
    return ParseCurveAllowlist(*text, file_or_dir);
  }
  std::vector<std::string> files;
  for (fs::directory_iterator it(file_or_dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".pub") continue;
    if (files.size() >= kMaxAllowlistKeys) {
      return Status::InvalidArgument(file_or_dir + ": more than " +
                                     std::to_string(kMaxAllowlistKeys) + " .pub files");
    }
    files.push_back(it->path().string());
  }
  if (ec) return Status::FileError(ec, "cannot list " + file_or_dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const auto& f : files) {
    auto key = LoadCurvePublicKey(f);
    if (!key.ok()) return key.status();
    if (seen.insert(*key).second) keys.push_back(*key);
  }
  if (keys.empty()) {
    return Status::InvalidArgument(file_or_dir +
                                   " holds no .pub file: no worker could connect; copy the "
                                   "workers' PREFIX.pub files into it");
  }
  return keys;
}

}  // namespace strider::proto
