// strider inspect CHECKPOINT|RUN_DIR: what a checkpoint holds, as lines of
// `key value` (the policy network, counters), with FNV-1a hashes of the bits
// of its vectors. Two runs of the same configuration and seed print the same
// lines from `generation` (ES) or `env_steps` (A3C) on, whatever their
// workers did (for A3C: with one learner); `run_id` and `elapsed_seconds`
// differ.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "app/commands.h"
#include "common/a3c_shape.h"
#include "common/policy_network.h"
#include "coordinator/a3c_checkpoint.h"
#include "coordinator/run_files.h"
#include "proto/convert.h"

namespace strider::app {
namespace {

// FNV-1a, 64 bits, over the little-endian bytes of each value's bits.
class Fnv1a {
 public:
  template <typename T>
  void Add(T value) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof(T));
    for (size_t b = 0; b < sizeof(T); ++b) {
      h_ ^= (bits >> (8 * b)) & 0xffu;
      h_ *= 0x100000001b3ull;
    }
  }
  template <typename Container>
  void AddAll(const Container& values) {
    for (const auto v : values) Add(v);
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

unsigned long long U(uint64_t v) { return static_cast<unsigned long long>(v); }

int InspectA3c(const coordinator::CheckpointBytes& file) {
  auto ckpt = coordinator::ParseA3cCheckpoint(file.bytes, file.path);
  if (!ckpt.ok()) {
    std::fprintf(stderr, "strider inspect: %s\n", ckpt.status().message().c_str());
    return 2;
  }
  const wire::A3cCheckpoint& c = ckpt->message;
  const common::A3cConfig& config = ckpt->config;
  Fnv1a params, rmsprop, obs;
  params.AddAll(c.params());
  rmsprop.AddAll(c.rmsprop_v());
  obs.AddAll(c.obs_totals().sum());
  obs.AddAll(c.obs_totals().sumsq());
  obs.Add(c.obs_totals().count());
  std::printf("algorithm a3c\n");
  std::printf("run_id %s\n", c.run_id().c_str());
  std::printf("elapsed_seconds %.3f\n", c.elapsed_seconds());
  std::printf("env_steps %llu\n", U(c.env_steps()));
  std::printf("policy %s\n", common::DescribePolicy(common::PolicyConfigOf(config)).c_str());
  std::printf("version %llu\n", U(c.version()));
  std::printf("params %d fnv1a64 %016llx\n", c.params_size(), U(params.value()));
  std::printf("rmsprop v fnv1a64 %016llx\n", U(rmsprop.value()));
  std::printf("obs_totals count %.17g fnv1a64 %016llx\n", c.obs_totals().count(), U(obs.value()));
  std::printf("episodes %llu\n", U(c.episodes()));
  std::printf("pushes applied %llu stale %llu duplicate %llu invalid %llu\n", U(c.pushes_applied()),
              U(c.pushes_stale()), U(c.pushes_duplicate()), U(c.pushes_invalid()));
  std::printf("best_eval_return %.17g\n", c.best_eval_return());
  return 0;
}

int RunInspect(const std::string& path) {
  auto file = coordinator::ReadCheckpointBytes(path);
  if (file.ok()) {
    auto kind = coordinator::CheckpointAlgorithm(file->bytes, file->path);
    if (kind.ok() && *kind == coordinator::CheckpointKind::kA3c) return InspectA3c(*file);
  }
  auto ckpt = coordinator::LoadCheckpoint(path);
  if (!ckpt.ok()) {
    std::fprintf(stderr, "strider inspect: %s\n", ckpt.status().message().c_str());
    return 2;
  }
  const wire::EsCheckpoint& c = *ckpt;
  Fnv1a params, adam, obs;
  params.AddAll(c.params());
  adam.AddAll(c.adam_m());
  adam.AddAll(c.adam_v());
  obs.AddAll(c.obs_totals().sum());
  obs.AddAll(c.obs_totals().sumsq());
  obs.Add(c.obs_totals().count());
  std::printf("run_id %s\n", c.run_id().c_str());
  std::printf("elapsed_seconds %.3f\n", c.elapsed_seconds());
  std::printf("generation %llu\n", U(c.generation()));
  const auto config = proto::FromWire(c.config());
  std::printf("policy %s\n", config.ok() ? common::DescribePolicy(*config).c_str()
                                         : ("unreadable: " + config.status().message()).c_str());
  std::printf("params %d fnv1a64 %016llx\n", c.params_size(), U(params.value()));
  std::printf("adam t %lld m,v fnv1a64 %016llx\n", static_cast<long long>(c.adam_t()),
              U(adam.value()));
  std::printf("obs_totals count %.17g fnv1a64 %016llx\n", c.obs_totals().count(), U(obs.value()));
  std::printf("episode_step_cap %u\n", c.episode_step_cap());
  std::printf("env_steps %llu\n", U(c.env_steps()));
  std::printf("episodes %llu\n", U(c.episodes()));
  std::printf("best_eval_return %.17g\n", c.best_eval_return());
  return 0;
}

}  // namespace

void RegisterInspect(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "inspect", "Print a checkpoint's generation and hashes of its parameters and state");
  cmd->add_option("checkpoint", *path, "Checkpoint file, or run folder (its latest)")->required();
  cmd->callback([path] { ExitCode() = RunInspect(*path); });
}

}  // namespace strider::app
