#include "run/run_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/str_format.h"
#include "run/checkpoint_file.h"
#include "run/write_faults.h"

namespace strider::run {

std::string NewRunId() {
  std::random_device rd;
  const uint32_t high = rd();
  return StrFormat("%08x%08x", high, static_cast<uint32_t>(rd()));
}

namespace fs = std::filesystem;

Status WriteCheckpointFile(const std::string& path, const google::protobuf::MessageLite& ckpt) {
  return WriteFileAtomically(path, SealCheckpoint(ckpt.SerializeAsString()));
}

Status SaveNumberedCheckpoint(const std::string& run_dir, const std::string& name,
                              const google::protobuf::MessageLite& ckpt) {
  const std::string bytes = SealCheckpoint(ckpt.SerializeAsString());
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  if (Status s = WriteFileAtomically((dir / name).string(), bytes); !s.ok()) return s;
  return WriteFileAtomically((dir / "latest.pb").string(), bytes);
}

Status SaveCheckpoint(const std::string& run_dir, const wire::EsCheckpoint& ckpt) {
  char name[64];
  std::snprintf(name, sizeof name, "gen-%06llu.pb",
                static_cast<unsigned long long>(ckpt.generation()));
  return SaveNumberedCheckpoint(run_dir, name, ckpt);
}

StatusOr<CheckpointBytes> ReadCheckpointBytes(const std::string& path_or_run_dir) {
  fs::path path = path_or_run_dir;
  std::error_code ec;
  if (fs::is_directory(path, ec)) path = path / "checkpoints" / "latest.pb";
  const auto size = fs::file_size(path, ec);
  if (ec) {
    return Status::FileError(
        ec, "cannot read checkpoint " + path.string() + ": " + ec.message() +
                "; pass a checkpoint file or a run folder holding checkpoints/latest.pb");
  }
  if (size > kMaxCheckpointBytes) {
    return Status::CorruptData("checkpoint " + path.string() + " is " + std::to_string(size) +
                               " bytes, over the limit of " + std::to_string(kMaxCheckpointBytes));
  }
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return Status::IoError("cannot read checkpoint " + path.string());
  auto unsealed = UnsealCheckpoint(file, path.string());
  if (!unsealed.ok()) return unsealed.status();
  return CheckpointBytes{path.string(), std::string(unsealed->message), unsealed->checksummed};
}

StatusOr<std::string> NewestGoodCheckpoint(
    const std::string& run_dir, const std::string& prefix,
    const std::function<Status(const CheckpointBytes&)>& check) {
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && it->path().extension() == ".pb") names.push_back(name);
  }
  std::sort(names.rbegin(), names.rend());
  for (const std::string& name : names) {
    auto file = ReadCheckpointBytes((dir / name).string());
    if (file.ok() && check(*file).ok()) return (dir / name).string();
  }
  const std::string what = "no good checkpoint in " + dir.string() + " (none of its " + prefix +
                           "*.pb reads and checks)";
  return names.empty() ? Status::NotFound(what) : Status::CorruptData(what);
}

StatusOr<ResumePoint> FindResumePoint(const std::string& run_dir, const std::string& prefix,
                                      const std::function<Status(const CheckpointBytes&)>& check,
                                      bool fall_back) {
  const std::string latest = (fs::path(run_dir) / "checkpoints" / "latest.pb").string();
  auto file = ReadCheckpointBytes(latest);
  Status bad = file.ok() ? check(*file) : file.status();
  if (bad.ok()) {
    return ResumePoint{latest, file->checksummed ? ""
                                                 : latest +
                                                       " has no checksum (written by an older "
                                                       "strider): it cannot be checked"};
  }
  if (!fs::exists(latest)) return bad;  // not a damaged run: a folder without one
  auto good = NewestGoodCheckpoint(run_dir, prefix, check);
  if (!good.ok())
    return Status::Error(bad.code(), bad.message() + "; and " + good.status().message());
  if (!fall_back) {
    return Status::Error(bad.code(),
                         bad.message() + ". The newest good checkpoint is " + *good +
                             ": pass --fall-back with --resume to resume from it (what came after "
                             "it is done again)");
  }
  return ResumePoint{*good, bad.message() + "; resuming from " + *good +
                                " instead (--fall-back): what came after it is done again"};
}

StatusOr<wire::EsCheckpoint> LoadCheckpoint(const std::string& path_or_run_dir, bool* checksummed) {
  auto file = ReadCheckpointBytes(path_or_run_dir);
  if (!file.ok()) return file.status();
  if (checksummed != nullptr) *checksummed = file->checksummed;
  return ParseCheckpoint(file->bytes, file->path);
}

StatusOr<wire::EsCheckpoint> ParseCheckpoint(std::string_view bytes, const std::string& name) {
  if (bytes.size() > kMaxCheckpointBytes) {
    return Status::CorruptData("checkpoint " + name + " is " + std::to_string(bytes.size()) +
                               " bytes, over the limit of " + std::to_string(kMaxCheckpointBytes));
  }
  wire::EsCheckpoint ckpt;
  if (!ckpt.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Status::CorruptData("checkpoint " + name +
                               " does not parse (truncated or not a strider checkpoint)");
  }
  if (ckpt.format_version() != kCheckpointFormat) {
    return Status::CorruptData("checkpoint " + name + " has format version " +
                               std::to_string(ckpt.format_version()) + ", this build reads " +
                               std::to_string(kCheckpointFormat));
  }
  return ckpt;
}

Status AppendMetricsLine(const std::string& run_dir, const std::string& json_line) {
  const std::string path = (fs::path(run_dir) / "metrics.jsonl").string();
  const int fd = sys::Open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Status::FromErrno("cannot open", path);
  const off_t before = ::lseek(fd, 0, SEEK_END);
  const std::string line = json_line + "\n";
  const ssize_t n = sys::Write(fd, line.data(), line.size(), path);  // one write: no torn lines
  if (n != static_cast<ssize_t>(line.size())) {
    const Status s = n < 0 ? Status::FromErrno("cannot append to", path)
                           : Status::IoError("cannot append to " + path + ": the disk took " +
                                             std::to_string(n) + " of " +
                                             std::to_string(line.size()) + " bytes (full?)");
    if (n > 0 && before >= 0) (void)::ftruncate(fd, before);  // no torn line left behind
    ::close(fd);
    return s;
  }
  if (::close(fd) != 0) return Status::FromErrno("cannot append to", path);
  return Status::Ok();
}

Status FilterMetrics(const std::string& run_dir,
                     const std::function<bool(const nlohmann::json&)>& keep) {
  const std::string path = (fs::path(run_dir) / "metrics.jsonl").string();
  std::ifstream in(path);
  if (!in) return Status::Ok();
  std::string kept, line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && keep(j)) kept += line + "\n";
  }
  return WriteFileAtomically(path, kept);
}

Status TruncateMetrics(const std::string& run_dir, uint64_t generation) {
  return FilterMetrics(run_dir, [generation](const nlohmann::json& j) {
    const auto g = j.find("generation");  // a row without one is foreign
    return g != j.end() && g->is_number_unsigned() && g->get<uint64_t>() < generation;
  });
}

}  // namespace strider::run
