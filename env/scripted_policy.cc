#include "env/scripted_policy.h"

#include "base/enum_names.h"

namespace strider::env {

namespace {

constexpr EnumName<ScriptedPolicyKind> kPolicyNames[] = {
    {ScriptedPolicyKind::kZero, "zero"},
    {ScriptedPolicyKind::kRandom, "random"},
    {ScriptedPolicyKind::kHeuristic, "heuristic"},
};

}  // namespace

std::optional<ScriptedPolicyKind> ParseScriptedPolicy(std::string_view name) {
  return ValueOf(kPolicyNames, name);
}

const char* ScriptedPolicyName(ScriptedPolicyKind kind) { return NameOf(kPolicyNames, kind); }

void ScriptedPolicy::Reset(uint64_t episode_seed) {
  action_rng_ = Generator(kRandomPolicySeedOffset + episode_seed);
  heuristic_.Reset();
  first_step_ = true;
}

Action ScriptedPolicy::Act(const Observation& obs) {
  const bool first = first_step_;
  first_step_ = false;
  switch (kind_) {
    case ScriptedPolicyKind::kZero:
      return Action{0, 0, 0, 0};
    case ScriptedPolicyKind::kRandom: {
      Action a{};
      for (double& v : a) v = static_cast<float>(action_rng_.Uniform(-1.0, 1.0));
      return a;
    }
    case ScriptedPolicyKind::kHeuristic:
      return first ? Action{0, 0, 0, 0} : heuristic_.Act(obs);
  }
  return Action{0, 0, 0, 0};
}

}  // namespace strider::env
