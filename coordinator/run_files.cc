#include "coordinator/run_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

namespace strider::coordinator {

std::string NewRunId() {
  std::random_device rd;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

namespace fs = std::filesystem;

namespace {

std::string Errno(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) return Status::Error("cannot create folder " + parent.string() + ": " + ec.message());
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(Errno("cannot create", tmp));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const Status s = Status::Error(Errno("cannot write", tmp));
      ::close(fd);
      return s;
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) return Status::Error(Errno("cannot flush", tmp));
  if (::rename(tmp.c_str(), path.c_str()) != 0) return Status::Error(Errno("cannot rename", tmp));
  return Status::Ok();
}

Status SaveCheckpoint(const std::string& run_dir, const wire::EsCheckpoint& ckpt) {
  const std::string bytes = ckpt.SerializeAsString();
  char name[64];
  std::snprintf(name, sizeof name, "gen-%06llu.pb",
                static_cast<unsigned long long>(ckpt.generation()));
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  if (Status s = WriteFileAtomically((dir / name).string(), bytes); !s.ok()) return s;
  return WriteFileAtomically((dir / "latest.pb").string(), bytes);
}

StatusOr<CheckpointBytes> ReadCheckpointBytes(const std::string& path_or_run_dir) {
  fs::path path = path_or_run_dir;
  std::error_code ec;
  if (fs::is_directory(path, ec)) path = path / "checkpoints" / "latest.pb";
  const auto size = fs::file_size(path, ec);
  if (ec) {
    return Status::Error("cannot read checkpoint " + path.string() + ": " + ec.message() +
                         "; pass a checkpoint file or a run folder holding checkpoints/latest.pb");
  }
  if (size > kMaxCheckpointBytes) {
    return Status::Error("checkpoint " + path.string() + " is " + std::to_string(size) +
                         " bytes, over the limit of " + std::to_string(kMaxCheckpointBytes));
  }
  std::ifstream in(path, std::ios::binary);
  CheckpointBytes out{path.string(), std::string((std::istreambuf_iterator<char>(in)),
                                                 std::istreambuf_iterator<char>())};
  if (!in.good() && !in.eof()) return Status::Error("cannot read checkpoint " + path.string());
  return out;
}

StatusOr<wire::EsCheckpoint> LoadCheckpoint(const std::string& path_or_run_dir) {
  auto file = ReadCheckpointBytes(path_or_run_dir);
  if (!file.ok()) return file.status();
  return ParseCheckpoint(file->bytes, file->path);
}

StatusOr<wire::EsCheckpoint> ParseCheckpoint(std::string_view bytes, const std::string& name) {
  if (bytes.size() > kMaxCheckpointBytes) {
    return Status::Error("checkpoint " + name + " is " + std::to_string(bytes.size()) +
                         " bytes, over the limit of " + std::to_string(kMaxCheckpointBytes));
  }
  wire::EsCheckpoint ckpt;
  if (!ckpt.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Status::Error("checkpoint " + name +
                         " does not parse (truncated or not a strider checkpoint)");
  }
  if (ckpt.format_version() != kCheckpointFormat) {
    return Status::Error("checkpoint " + name + " has format version " +
                         std::to_string(ckpt.format_version()) + ", this build reads " +
                         std::to_string(kCheckpointFormat));
  }
  return ckpt;
}

Status AppendMetricsLine(const std::string& run_dir, const std::string& json_line) {
  const std::string path = (fs::path(run_dir) / "metrics.jsonl").string();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(Errno("cannot open", path));
  const std::string line = json_line + "\n";
  const ssize_t n = ::write(fd, line.data(), line.size());  // one write: no torn lines
  ::close(fd);
  if (n != static_cast<ssize_t>(line.size())) return Status::Error(Errno("cannot append to", path));
  return Status::Ok();
}

Status TruncateMetrics(const std::string& run_dir, uint64_t generation) {
  const std::string path = (fs::path(run_dir) / "metrics.jsonl").string();
  std::ifstream in(path);
  if (!in) return Status::Ok();
  std::string kept, line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.contains("generation") || !j["generation"].is_number_unsigned())
      continue;  // a torn or foreign line
    if (j["generation"].get<uint64_t>() < generation) kept += line + "\n";
  }
  return WriteFileAtomically(path, kept);
}

}  // namespace strider::coordinator
