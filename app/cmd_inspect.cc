// strider inspect CHECKPOINT|RUN_DIR: what a checkpoint holds, as lines of
// `key value`, with FNV-1a hashes of the bits of its vectors. Two runs of the
// same configuration and seed print the same lines from `generation` on,
// whatever their workers did; `run_id` and `elapsed_seconds` differ.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "app/commands.h"
#include "coordinator/run_files.h"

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

int RunInspect(const std::string& path) {
  bool checksummed = true;
  auto ckpt = coordinator::LoadCheckpoint(path, &checksummed);
  if (!ckpt.ok()) {
    std::fprintf(stderr, "strider inspect: %s\n", ckpt.status().message().c_str());
    return 2;
  }
  if (!checksummed) {
    std::fprintf(stderr,
                 "strider inspect: note: %s has no checksum (written by an older strider): it "
                 "cannot be checked\n",
                 path.c_str());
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
