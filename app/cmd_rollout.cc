// strider rollout: one episode per seed with a scripted policy, on a fresh
// environment each; per-episode lines, then a summary of the returns.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/env_flags.h"
#include "app/exit_codes.h"
#include "app/seed_range.h"
#include "common/return_stats.h"
#include "env/episode.h"

namespace strider::app {
namespace {

struct RolloutOptions {
  std::string policy = "heuristic";  // zero | random | heuristic
  std::string seeds = "0:10";        // A:B, half-open
  bool hardcore = false;
  bool jsonl = false;  // one JSON object per episode instead of text
  bool hash = false;   // also print each episode's trajectory hash
};

void PrintEpisode(const env::EpisodeResult& e, bool jsonl, bool hash) {
  char hex[24];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(e.trajectory_hash));
  if (jsonl) {
    nlohmann::ordered_json j;
    j["seed"] = e.seed;
    j["steps"] = e.steps;
    j["ret"] = e.ret;
    j["terminated"] = e.terminated;
    j["truncated"] = e.truncated;
    j["final_hull_x"] = static_cast<double>(e.final_hull_x);
    if (hash) j["trajectory_hash"] = hex;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("seed=%llu steps=%d ret=%.3f terminated=%d truncated=%d final_hull_x=%.3f%s%s\n",
                static_cast<unsigned long long>(e.seed), e.steps, e.ret, e.terminated ? 1 : 0,
                e.truncated ? 1 : 0, static_cast<double>(e.final_hull_x),
                hash ? " trajectory_hash=" : "", hash ? hex : "");
  }
  std::fflush(stdout);
}

int Run(const RolloutOptions& o) {
  const auto range = ParseSeedRange(o.seeds);
  if (!range.ok()) {
    return Fail("rollout", range.status());
  }
  const auto kind = env::ParseScriptedPolicy(o.policy);
  if (!kind) {
    std::fprintf(stderr, "strider rollout: unknown policy '%s'; use zero, random or heuristic\n",
                 o.policy.c_str());
    return 2;
  }
  env::ScriptedPolicy policy(*kind);
  common::ReturnStats stats;
  long long steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (uint64_t seed = range->begin; seed < range->end; ++seed) {
    env::BipedalWalker walker(env::WalkerOptions{.hardcore = o.hardcore});
    const env::EpisodeResult e = env::RunEpisode(walker, seed, policy);
    PrintEpisode(e, o.jsonl, o.hash);
    stats.Add(e.ret);
    steps += e.steps;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The summary goes to stderr with --jsonl so that stdout stays pure JSON Lines.
  std::FILE* out = o.jsonl ? stderr : stdout;
  std::fprintf(out,
               "summary: %s %s episodes=%.0f return mean=%.3f std=%.3f min=%.3f max=%.3f "
               "steps=%lld (%.0f steps/s)\n",
               o.hardcore ? "hardcore" : "normal", o.policy.c_str(),
               static_cast<double>(stats.count()), stats.mean(), stats.std(), stats.min(),
               stats.max(), steps, static_cast<double>(steps) / std::max(secs, 1e-9));
  return 0;
}

}  // namespace

void RegisterRollout(CLI::App& app, Commands& commands) {
  auto [cmd, opts] = commands.Add<RolloutOptions>(
      app, "rollout", "Run one episode per seed with a scripted policy and print the outcomes",
      Run);
  AddScriptedPolicyFlag(cmd, &opts->policy, "zero | random | heuristic");
  AddSeedsFlag(cmd, &opts->seeds);
  AddHardcoreFlag(cmd, &opts->hardcore);
  AddEpisodeJsonlFlag(cmd, &opts->jsonl, "seed, steps, ret, terminated, truncated, final_hull_x");
  cmd->add_flag("--hash", opts->hash,
                "Also print each episode's trajectory hash (FNV-1a of every observation, "
                "reward and flag): equal hashes mean bit-identical episodes");
}

}  // namespace strider::app
