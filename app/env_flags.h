// The environment flags that several subcommands share (`rollout`, `render`),
// each defined once: the hardcore terrain, and a scripted policy by name
// (env/scripted_policy.h owns the names).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "env/scripted_policy.h"

namespace strider::app {

inline CLI::Option* AddHardcoreFlag(CLI::App* cmd, bool* hardcore) {
  return cmd->add_flag("--hardcore", *hardcore, "BipedalWalkerHardcore-v3 terrain");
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
