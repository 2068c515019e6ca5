// strider inspect CHECKPOINT|RUN_DIR: what a checkpoint holds, as lines of
// `key value` (the algorithm, terrain, policy network, counters), with FNV-1a
// hashes of the bits of its vectors. Two runs of the same configuration and
// seed print the same lines after `run_id` and `elapsed_seconds`, whatever
// their workers did. ES and A3C checkpoints alike (`algorithm es|a3c`).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "common/policy_network.h"
#include "config/a3c_shape.h"
#include "env/spaces.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/run_files.h"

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

// The lines both algorithms' checkpoints share, after run_id and elapsed_seconds.
template <typename Stats>
void PrintObsTotals(const Stats& t) {
  Fnv1a obs;
  obs.AddAll(t.sum());
  obs.AddAll(t.sumsq());
  obs.Add(t.count());
  std::printf("obs_totals count %.17g fnv1a64 %016llx\n", t.count(), U(obs.value()));
}

// The lines both kinds of checkpoint start with.
template <class Checkpoint>
void PrintRunLines(const Checkpoint& c, const char* algorithm) {
  std::printf("run_id %s\n", c.run_id().c_str());
  std::printf("elapsed_seconds %.3f\n", c.elapsed_seconds());
  std::printf("algorithm %s\n", algorithm);
  std::printf("env %s\n", env::EnvId(c.config().hardcore()));
}

int InspectEs(const wire::EsCheckpoint& c) {
  Fnv1a params, adam;
  params.AddAll(c.params());
  adam.AddAll(c.adam_m());
  adam.AddAll(c.adam_v());
  PrintRunLines(c, "es");
  const auto config = proto::FromWire(c.config());
  std::printf("policy %s\n", config.ok() ? common::DescribePolicy(*config).c_str()
                                         : ("unreadable: " + config.status().message()).c_str());
  std::printf("generation %llu\n", U(c.generation()));
  std::printf("params %d fnv1a64 %016llx\n", c.params_size(), U(params.value()));
  std::printf("adam t %lld m,v fnv1a64 %016llx\n", static_cast<long long>(c.adam_t()),
              U(adam.value()));
  PrintObsTotals(c.obs_totals());
  std::printf("episode_step_cap %u\n", c.episode_step_cap());
  std::printf("env_steps %llu\n", U(c.env_steps()));
  std::printf("episodes %llu\n", U(c.episodes()));
  std::printf("best_eval_return %.17g\n", c.best_eval_return());
  return 0;
}

int InspectA3c(const wire::A3cCheckpoint& c, const config::A3cConfig& config) {
  Fnv1a params, rmsprop;
  params.AddAll(c.params());
  rmsprop.AddAll(c.rmsprop_v());
  PrintRunLines(c, "a3c");
  std::printf("policy %s\n", common::DescribePolicy(config::PolicyConfigOf(config)).c_str());
  std::printf("version %llu\n", U(c.version()));
  std::printf("params %d fnv1a64 %016llx\n", c.params_size(), U(params.value()));
  std::printf("rmsprop v fnv1a64 %016llx\n", U(rmsprop.value()));
  PrintObsTotals(c.obs_totals());
  std::printf("env_steps %llu\n", U(c.env_steps()));
  std::printf("episodes %llu\n", U(c.episodes()));
  std::printf("pushes applied %llu stale %llu duplicate %llu invalid %llu\n", U(c.pushes_applied()),
              U(c.pushes_stale()), U(c.pushes_duplicate()), U(c.pushes_invalid()));
  std::printf("best_eval_return %.17g\n", c.best_eval_return());
  return 0;
}

int RunInspect(const std::string& path) {
  auto fail = [](const Status& s) { return Fail("inspect", s); };
  auto file = run::ReadCheckpointBytes(path);
  if (!file.ok()) return fail(file.status());
  if (!file->checksummed) {
    std::fprintf(stderr,
                 "strider inspect: note: %s has no checksum (written by an older strider): it "
                 "cannot be checked\n",
                 path.c_str());
  }
  auto kind = run::CheckpointAlgorithm(file->bytes, file->path);
  if (!kind.ok()) return fail(kind.status());
  if (*kind == run::CheckpointKind::kA3c) {
    auto c = run::ParseA3cCheckpoint(file->bytes, file->path);
    if (!c.ok()) return fail(c.status());
    return InspectA3c(c->message, c->config);
  }
  auto c = run::ParseCheckpoint(file->bytes, file->path);
  if (!c.ok()) return fail(c.status());
  return InspectEs(*c);
}

}  // namespace

void RegisterInspect(CLI::App& app, Commands& commands) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "inspect", "Print a checkpoint's generation and hashes of its parameters and state");
  cmd->add_option("checkpoint", *path, "Checkpoint file, or run folder (its latest)")->required();
  commands.Set(cmd, [path] { return RunInspect(*path); });
}

}  // namespace strider::app
