// The reference's scripted policies, used by `strider rollout`, the parity
// checks and the benchmarks:
//   zero       [0, 0, 0, 0] on every step;
//   random     uniform(-1, 1) per entry, rounded to float, from a Generator
//              seeded with 1000000 + episode seed (the golden files' stream);
//   heuristic  [0, 0, 0, 0] on the first step, then the heuristic controller
//              applied to the previous observation (the reference's driver).
#pragma once

#include <optional>
#include <string_view>

#include "env/heuristic.h"
#include "env/observation.h"
#include "env/rng.h"

namespace strider::env {

enum class ScriptedPolicyKind { kZero, kRandom, kHeuristic };

// Parses "zero", "random" or "heuristic".
std::optional<ScriptedPolicyKind> ParseScriptedPolicy(std::string_view name);
const char* ScriptedPolicyName(ScriptedPolicyKind kind);

class ScriptedPolicy {
 public:
  explicit ScriptedPolicy(ScriptedPolicyKind kind) : kind_(kind) {}
  // Starts an episode on environment seed `episode_seed`.
  void Reset(uint64_t episode_seed);
  // The action for the next step, given the latest observation.
  Action Act(const Observation& obs);

 private:
  ScriptedPolicyKind kind_;
  Generator action_rng_{0};
  HeuristicController heuristic_;
  bool first_step_ = true;
};

inline constexpr uint64_t kRandomPolicySeedOffset = 1000000;

}  // namespace strider::env
