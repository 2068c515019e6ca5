#include "run/tensorboard_writer.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "proto/tensorboard.pb.h"
#include "run/tfrecord.h"
#include "run/write_faults.h"

namespace strider::run {
namespace {

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return buf;
}

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

StatusOr<TensorBoardWriter> TensorBoardWriter::Open(const std::string& run_dir) {
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);
  if (ec) return Status::IoError("cannot create " + run_dir + ": " + ec.message());
  const double now = NowSeconds();
  const std::string base = run_dir + "/events.out.tfevents." +
                           std::to_string(static_cast<int64_t>(now)) + "." + HostName();
  std::string path = base;
  for (int k = 1; std::filesystem::exists(path, ec); ++k) path = base + "." + std::to_string(k);
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (f == nullptr) return Status::IoError("cannot open " + path + ": " + std::strerror(errno));
  TensorBoardWriter w(path, f);
  tb::Event e;
  e.set_wall_time(now);
  e.set_file_version(kEventFileVersion);
  if (Status s = w.Append(e.SerializeAsString()); !s.ok()) return s;
  if (Status s = w.Flush(); !s.ok()) return s;
  return w;
}

Status TensorBoardWriter::AddScalars(int64_t step, double wall_time,
                                     const std::vector<std::pair<std::string, float>>& scalars) {
  tb::Event e;
  e.set_wall_time(wall_time);
  e.set_step(step);
  tb::Summary* summary = e.mutable_summary();
  for (const auto& [tag, value] : scalars) {
    tb::Summary::Value* v = summary->add_value();
    v->set_tag(tag);
    v->set_simple_value(value);
  }
  return Append(e.SerializeAsString());
}

Status TensorBoardWriter::Append(const std::string& event_bytes) {
  const std::string record = FrameTfRecord(event_bytes);
  if (const int err = sys::Injected(WriteStep::kWrite, path_)) {
    return Status::FileError(err, "cannot write " + path_ + ": " + std::strerror(err));
  }
  if (std::fwrite(record.data(), 1, record.size(), file_.get()) != record.size()) {
    return Status::IoError("cannot write " + path_ + ": " + std::strerror(errno));
  }
  return Status::Ok();
}

Status TensorBoardWriter::Flush() {
  if (std::fflush(file_.get()) != 0) {
    return Status::IoError("cannot write " + path_ + ": " + std::strerror(errno));
  }
  return Status::Ok();
}

}  // namespace strider::run
