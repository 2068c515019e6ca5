// What Gymnasium registers of the two environments: their ids, time limits
// and reward threshold, and the bounds of the observation and action spaces
// (SEMANTICS.md section 4; the observation is not clipped to them). The one
// copy: the Python package takes them from here (python/src/module.cc).
#pragma once

#include <array>
#include <numbers>

#include "env/constants.h"
#include "env/observation.h"

namespace strider::env {

struct RegisteredEnv {
  const char* id;  // Gymnasium's; strider's Python ids put "strider/" before it
  bool hardcore;
  int max_episode_steps;
};
inline constexpr RegisteredEnv kRegisteredEnvs[] = {
    {"BipedalWalker-v3", false, kMaxStepsNormal},
    {"BipedalWalkerHardcore-v3", true, kMaxStepsHardcore},
};
inline constexpr double kRewardThreshold = kSolvedReturn;
// Gymnasium's id of the normal or the hardcore environment.
constexpr const char* EnvId(bool hardcore) { return kRegisteredEnvs[hardcore ? 1 : 0].id; }

namespace spaces_internal {
inline constexpr float kPi = std::numbers::pi_v<float>;
}  // namespace spaces_internal

// Box(low, high) of one observation, float32: angles within +-pi, speeds
// within +-5, contacts in [0, 5] (the reference's bounds, as written there),
// lidar fractions within +-1.
inline constexpr std::array<float, kObsSize> kObsLow = {-spaces_internal::kPi,
                                                        -5,
                                                        -5,
                                                        -5,
                                                        -spaces_internal::kPi,
                                                        -5,
                                                        -spaces_internal::kPi,
                                                        -5,
                                                        -0.0f,
                                                        -spaces_internal::kPi,
                                                        -5,
                                                        -spaces_internal::kPi,
                                                        -5,
                                                        -0.0f,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1,
                                                        -1};
inline constexpr std::array<float, kObsSize> kObsHigh = {spaces_internal::kPi,
                                                         5,
                                                         5,
                                                         5,
                                                         spaces_internal::kPi,
                                                         5,
                                                         spaces_internal::kPi,
                                                         5,
                                                         5,
                                                         spaces_internal::kPi,
                                                         5,
                                                         spaces_internal::kPi,
                                                         5,
                                                         5,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1,
                                                         1};
inline constexpr std::array<float, kActionSize> kActionLow = {-1, -1, -1, -1};
inline constexpr std::array<float, kActionSize> kActionHigh = {1, 1, 1, 1};

}  // namespace strider::env
