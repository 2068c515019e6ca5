#include "env/heuristic.h"

#include <algorithm>
#include <optional>

namespace strider::env {
namespace {

constexpr double kSpeed = 0.29;
constexpr double kSupportKneeAngle = 0.1;

// Python's `if target:` treats an unset target and a target of 0.0 alike.
bool Truthy(const std::optional<double>& v) { return v.has_value() && *v != 0.0; }

}  // namespace

Action HeuristicController::Act(const Observation& obs) {
  double s[kObsSize];
  for (int k = 0; k < kObsSize; ++k) s[k] = obs[k];
  const int moving_base = 4 + 5 * moving_leg_;
  const int supporting_base = 4 + 5 * supporting_leg_;
  std::optional<double> hip_targ[2];
  std::optional<double> knee_targ[2];
  double hip_todo[2] = {0.0, 0.0};
  double knee_todo[2] = {0.0, 0.0};

  if (state_ == kStayOnOneLeg) {
    hip_targ[moving_leg_] = 1.1;
    knee_targ[moving_leg_] = -0.6;
    supporting_knee_angle_ += 0.03;
    if (s[2] > kSpeed) supporting_knee_angle_ += 0.03;
    supporting_knee_angle_ = std::min(supporting_knee_angle_, kSupportKneeAngle);
    knee_targ[supporting_leg_] = supporting_knee_angle_;
    if (s[supporting_base + 0] < 0.10) state_ = kPutOtherDown;
  }
  if (state_ == kPutOtherDown) {
    hip_targ[moving_leg_] = +0.1;
    knee_targ[moving_leg_] = kSupportKneeAngle;
    knee_targ[supporting_leg_] = supporting_knee_angle_;
    if (s[moving_base + 4] != 0.0) {
      state_ = kPushOff;
      supporting_knee_angle_ = std::min(s[moving_base + 2], kSupportKneeAngle);
    }
  }
  if (state_ == kPushOff) {
    knee_targ[moving_leg_] = supporting_knee_angle_;
    knee_targ[supporting_leg_] = +1.0;
    if (s[supporting_base + 2] > 0.88 || s[2] > 1.2 * kSpeed) {
      state_ = kStayOnOneLeg;
      moving_leg_ = 1 - moving_leg_;
      supporting_leg_ = 1 - moving_leg_;
    }
  }

  if (Truthy(hip_targ[0])) hip_todo[0] = 0.9 * (*hip_targ[0] - s[4]) - 0.25 * s[5];
  if (Truthy(hip_targ[1])) hip_todo[1] = 0.9 * (*hip_targ[1] - s[9]) - 0.25 * s[10];
  if (Truthy(knee_targ[0])) knee_todo[0] = 4.0 * (*knee_targ[0] - s[6]) - 0.25 * s[7];
  if (Truthy(knee_targ[1])) knee_todo[1] = 4.0 * (*knee_targ[1] - s[11]) - 0.25 * s[12];

  hip_todo[0] -= 0.9 * (0 - s[0]) - 1.5 * s[1];  // keep the head level
  hip_todo[1] -= 0.9 * (0 - s[0]) - 1.5 * s[1];
  knee_todo[0] -= 15.0 * s[3];  // damp vertical oscillation
  knee_todo[1] -= 15.0 * s[3];

  const double a[4] = {hip_todo[0], knee_todo[0], hip_todo[1], knee_todo[1]};
  Action out{};
  for (int k = 0; k < 4; ++k) out[k] = std::clamp(0.5 * a[k], -1.0, 1.0);
  return out;
}

}  // namespace strider::env
