// strider evaluate CHECKPOINT: the noise-free policy on held-out seeds with
// the true reward; mean, std, min, max, and whether it counts as solved.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "app/checkpoint_policy.h"
#include "app/commands.h"
#include "app/seed_range.h"
#include "common/es_seeds.h"
#include "worker/episode_runner.h"

namespace strider::app {
namespace {

struct EvaluateOptions {
  std::string checkpoint;  // file, or run folder (its latest checkpoint)
  int episodes = 100;
  std::string seeds;  // A:B; default the held-out evaluation seeds 2^30 + j
  int threads = 0;    // 0 = one per core
};

int RunEvaluate(const EvaluateOptions& o) {
  auto ckpt = LoadCheckpointPolicy(o.checkpoint);
  if (!ckpt.ok()) {
    std::fprintf(stderr, "strider evaluate: %s\n", ckpt.status().message().c_str());
    return 2;
  }
  if (!ckpt->checksummed) {
    std::fprintf(stderr,
                 "strider evaluate: note: %s has no checksum (written by an older strider): it "
                 "cannot be checked\n",
                 o.checkpoint.c_str());
  }
  const common::EsConfig& config = ckpt->config;
  std::vector<uint64_t> seeds;
  if (!o.seeds.empty()) {
    auto r = ParseSeedRange(o.seeds);
    if (!r.ok()) {
      std::fprintf(stderr, "strider evaluate: %s\n", r.status().message().c_str());
      return 2;
    }
    for (uint64_t s = r->begin; s < r->end; ++s) seeds.push_back(s);
  } else {
    for (int j = 0; j < o.episodes; ++j) seeds.push_back(common::EvalEnvSeed(j));
  }
  const int threads = std::max(
      1, o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  std::printf("evaluating %s (%s %s %llu, %s) on %zu episodes, %d thread(s)\n",
              o.checkpoint.c_str(), ckpt->algorithm == "a3c" ? "A3C" : "ES",
              ckpt->algorithm == "a3c" ? "after env steps" : "generation",
              static_cast<unsigned long long>(ckpt->generation),
              config.hardcore ? "BipedalWalkerHardcore-v3" : "BipedalWalker-v3", seeds.size(),
              threads);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> returns = RunPolicyEpisodes(*ckpt, seeds, threads, [&](size_t d) {
    if (d % 10 == 0 || d == seeds.size()) {
      std::fprintf(stderr, "  %zu/%zu episodes (%.1f s)\n", d, seeds.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  });
  double sum = 0, sq = 0;
  for (double r : returns) {
    sum += r;
    sq += r * r;
  }
  const double n = static_cast<double>(returns.size());
  const double mean = sum / n;
  const double sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
  const auto [lo, hi] = std::minmax_element(returns.begin(), returns.end());
  const bool solved = returns.size() >= 100 && mean >= 300.0;
  std::printf("episodes=%zu mean=%.2f std=%.2f min=%.2f max=%.2f solved=%s%s\n", returns.size(),
              mean, sd, *lo, *hi, solved ? "yes" : "no",
              returns.size() < 100 ? " (solved needs >= 100 episodes)" : "");
  return 0;
}

}  // namespace

void RegisterEvaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Run a checkpoint's policy on held-out seeds; solved = mean >= 300 over 100");
  cmd->add_option("checkpoint", o->checkpoint, "Checkpoint file or run folder")->required();
  cmd->add_option("--episodes", o->episodes, "Episodes (held-out seeds 2^30 + j)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Environment seeds A:B instead of the held-out ones");
  cmd->add_option("--threads", o->threads, "Threads (0 = one per core)")->capture_default_str();
  cmd->callback([o] { ExitCode() = RunEvaluate(*o); });
}

}  // namespace strider::app
