#include "run/a3c_checkpoint.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "config/a3c_shape.h"
#include "proto/convert.h"
#include "run/checkpoint_file.h"
#include "run/run_files.h"

namespace strider::run {

namespace {

// Only field 1 of either checkpoint message.
StatusOr<uint32_t> FormatVersion(std::string_view bytes, const std::string& name) {
  wire::CheckpointProbe probe;  // field 1 is format_version in both messages
  if (bytes.size() > kMaxCheckpointBytes) {
    return Status::CorruptData("checkpoint " + name + " is " + std::to_string(bytes.size()) +
                               " bytes, over the limit of " + std::to_string(kMaxCheckpointBytes));
  }
  if (!probe.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Status::CorruptData("checkpoint " + name +
                               " does not parse (truncated or not a strider checkpoint)");
  }
  return probe.format_version();
}

}  // namespace

StatusOr<CheckpointKind> CheckpointAlgorithm(std::string_view bytes, const std::string& name) {
  auto v = FormatVersion(bytes, name);
  if (!v.ok()) return v.status();
  if (*v == kCheckpointFormat) return CheckpointKind::kEs;
  if (*v == kA3cCheckpointFormat) return CheckpointKind::kA3c;
  return Status::CorruptData("checkpoint " + name + " has format version " + std::to_string(*v) +
                             "; this build reads " + std::to_string(kCheckpointFormat) +
                             " (ES) and " + std::to_string(kA3cCheckpointFormat) + " (A3C)");
}

StatusOr<A3cCheckpointData> ParseA3cCheckpoint(std::string_view bytes, const std::string& name) {
  auto v = FormatVersion(bytes, name);
  if (!v.ok()) return v.status();
  auto bad = [&](const std::string& what) {
    return Status::CorruptData("checkpoint " + name + ": " + what);
  };
  if (*v != kA3cCheckpointFormat) {
    return bad("format version " + std::to_string(*v) + " is not an A3C checkpoint's (" +
               std::to_string(kA3cCheckpointFormat) + ")");
  }
  A3cCheckpointData d;
  if (!d.message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return bad("does not parse");
  }
  const wire::A3cCheckpoint& m = d.message;
  auto config = proto::FromWire(m.config());
  if (!config.ok()) return bad(config.status().message());
  d.config = *config;
  const int n = common::ActorCritic(config::A3cShape(d.config)).num_params();
  if (m.params_size() != n) {
    return bad("holds " + std::to_string(m.params_size()) +
               " parameters, its configuration's network has " + std::to_string(n));
  }
  for (float p : m.params()) {
    if (!std::isfinite(p) || std::abs(p) > common::kMaxAbsParam) {
      return bad("a parameter is not finite or beyond +-1e6");
    }
  }
  if (m.rmsprop_v_size() != n) return bad("the optimizer state does not match the parameters");
  auto stats = proto::FromWire(m.obs_totals(), 24);
  if (!stats.ok()) return bad(stats.status().message());
  d.obs_totals = *stats;
  if (static_cast<uint32_t>(m.staleness_histogram_size()) != d.config.max_staleness + 2u) {
    return bad("the staleness histogram has the wrong number of bins");
  }
  if (!std::isfinite(m.elapsed_seconds()) || m.elapsed_seconds() < 0) {
    return bad("elapsed_seconds is not a finite non-negative number");
  }
  return d;
}

StatusOr<A3cCheckpointData> LoadA3cCheckpoint(const std::string& path_or_run_dir) {
  auto file = ReadCheckpointBytes(path_or_run_dir);
  if (!file.ok()) return file.status();
  return ParseA3cCheckpoint(file->bytes, file->path);
}

std::vector<float> A3cPolicyParams(const A3cCheckpointData& ckpt) {
  const int n = common::ActorCritic(config::A3cShape(ckpt.config)).policy_params();
  return {ckpt.message.params().begin(), ckpt.message.params().begin() + n};
}

StatusOr<wire::EsCheckpoint> LoadWarmStartCheckpoint(const std::string& path_or_run_dir,
                                                     bool* checksummed) {
  auto file = ReadCheckpointBytes(path_or_run_dir);
  if (!file.ok()) return file.status();
  if (checksummed != nullptr) *checksummed = file->checksummed;
  auto kind = CheckpointAlgorithm(file->bytes, file->path);
  if (!kind.ok()) return kind.status();
  if (*kind == CheckpointKind::kEs) return ParseCheckpoint(file->bytes, file->path);
  auto a3c = ParseA3cCheckpoint(file->bytes, file->path);
  if (!a3c.ok()) return a3c.status();
  wire::EsCheckpoint es;
  proto::ToWire(config::PolicyConfigOf(a3c->config), es.mutable_config());
  const std::vector<float> params = A3cPolicyParams(*a3c);
  es.mutable_params()->Assign(params.begin(), params.end());
  proto::ToWire(a3c->obs_totals, es.mutable_obs_totals());
  return es;
}

Status SaveA3cCheckpoint(const std::string& run_dir, const wire::A3cCheckpoint& ckpt) {
  char name[64];
  std::snprintf(name, sizeof name, "steps-%010llu.pb",
                static_cast<unsigned long long>(ckpt.env_steps()));
  return SaveNumberedCheckpoint(run_dir, name, ckpt);
}

Status TruncateA3cMetrics(const std::string& run_dir, uint64_t env_steps) {
  return FilterMetrics(run_dir, [env_steps](const nlohmann::json& j) {
    const auto steps = j.find("env_steps_total");
    return steps == j.end() || !steps->is_number() ||
           steps->get<double>() <= static_cast<double>(env_steps);
  });
}

}  // namespace strider::run
