#include "env/observation.h"

#include <algorithm>
#include <cmath>

#include "env/constants.h"

namespace strider::env {

Observation MakeObservation(const BodyState& hull, const std::array<JointState, 4>& joints,
                            const std::array<bool, 2>& shin_contact, const Lidar& lidar) {
  Observation o{};
  o[0] = hull.angle;
  o[1] = static_cast<float>(2.0 * hull.omega / kFps);
  o[2] = static_cast<float>(0.3 * hull.vx * (kViewportW / kScale) / kFps);
  o[3] = static_cast<float>(0.3 * hull.vy * (kViewportH / kScale) / kFps);
  for (int leg = 0; leg < 2; ++leg) {
    const JointState& hip = joints[2 * leg];
    const JointState& knee = joints[2 * leg + 1];
    const int b = kObsLegBase[leg];
    o[b + 0] = hip.angle;
    o[b + 1] = static_cast<float>(hip.speed / kSpeedHip);
    o[b + 2] = static_cast<float>(knee.angle + 1.0);
    o[b + 3] = static_cast<float>(knee.speed / kSpeedKnee);
    o[b + 4] = shin_contact[leg] ? 1.0f : 0.0f;
  }
  std::copy(lidar.begin(), lidar.end(), o.begin() + kObsLidar);
  return o;
}

double Shaping(float hull_x, float hull_angle) {
  double shaping = 130 * static_cast<double>(hull_x) / kScale;
  shaping -= 5.0 * std::abs(static_cast<double>(hull_angle));
  return shaping;
}

RewardResult ComputeReward(float hull_x, float hull_angle, const Action& action, bool game_over,
                           std::optional<double>& prev_shaping) {
  const double shaping = Shaping(hull_x, hull_angle);
  double reward = 0;
  if (prev_shaping.has_value()) reward = shaping - *prev_shaping;
  prev_shaping = shaping;
  for (double a : action) reward -= 0.00035 * kMotorsTorque * std::clamp(std::abs(a), 0.0, 1.0);
  RewardResult r{reward, false};
  if (game_over || hull_x < 0) {
    r.reward = -100;
    r.terminated = true;
  }
  if (hull_x > kFinishX) r.terminated = true;
  return r;
}

}  // namespace strider::env
