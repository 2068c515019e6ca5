// The environment flags that several subcommands share (`rollout`, `render`,
// `evaluate`), each defined once: the hardcore terrain, a scripted policy by
// name (env/scripted_policy.h owns the names), a seed range, and episodes as
// JSON Lines.
#pragma once

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "env/scripted_policy.h"

namespace strider::app {

inline CLI::Option* AddHardcoreFlag(CLI::App* cmd, bool* hardcore) {
  return cmd->add_flag("--hardcore", *hardcore, "BipedalWalkerHardcore-v3 terrain");
}

// --seeds A:B: the environment seeds A .. B - 1; `more` says what the
// command does with them.
inline CLI::Option* AddSeedsFlag(CLI::App* cmd, std::string* seeds, const std::string& more = "") {
  return cmd->add_option("--seeds", *seeds, "Environment seeds A:B (B exclusive)" + more);
}

// --jsonl: one JSON object per episode on stdout, with `keys`; the rest of
// the output goes to stderr, so that stdout stays pure JSON Lines.
inline CLI::Option* AddEpisodeJsonlFlag(CLI::App* cmd, bool* jsonl, const std::string& keys) {
  return cmd->add_flag(
      "--jsonl", *jsonl,
      "One JSON object per episode on stdout (keys " + keys + "); the rest goes to stderr");
}

// --threads N for the episodes a command runs itself: 0, the default, is one
// per core; ThreadCount gives the number to start (at least 1).
inline CLI::Option* AddThreadsFlag(CLI::App* cmd, int* threads) {
  return cmd->add_option("--threads", *threads, "Threads (0 = one per core)")
      ->check(CLI::Range(0, 1024));
}
inline int ThreadCount(int flag) {
  return std::max(1, flag > 0 ? flag : static_cast<int>(std::thread::hardware_concurrency()));
}

// --policy zero | random | heuristic.
inline CLI::Option* AddScriptedPolicyFlag(CLI::App* cmd, std::string* policy,
                                          const std::string& help) {
  std::vector<std::string> names;
  for (auto kind : {env::ScriptedPolicyKind::kZero, env::ScriptedPolicyKind::kRandom,
                    env::ScriptedPolicyKind::kHeuristic}) {
    names.emplace_back(env::ScriptedPolicyName(kind));
  }
  return cmd->add_option("--policy", *policy, help)->check(CLI::IsMember(names));
}

}  // namespace strider::app
