// The 24-float observation, the reward and the termination rule, as pure
// functions of the Box2D state (SEMANTICS.md sections 4, 6 and 7). Every
// entry is computed in double from the f32 state, in the reference's operation
// order, and rounded to float once, so they are bit-exact given the same state.
#pragma once

#include <array>
#include <optional>

namespace strider::env {

// Observation layout (24 x float32). Angles in radians, measured from each
// joint's reference angle; speeds scaled as in the reference. Not clipped.
//   0  hull angle                       hull.angle
//   1  hull angular velocity            2.0 * omega / 50
//   2  hull horizontal velocity         0.3 * vx * (600/30) / 50
//   3  hull vertical velocity           0.3 * vy * (400/30) / 50
//   4  hip L angle                      (range about [-0.8, 1.1])
//   5  hip L speed                      joint speed / 4
//   6  knee L angle + 1                 (knee range [-1.6, -0.1] -> [-0.6, 0.9])
//   7  knee L speed                     joint speed / 6
//   8  shin L ground contact            1.0 or 0.0 (the reference's boolean flag)
//   9  hip R angle
//   10 hip R speed / 4
//   11 knee R angle + 1
//   12 knee R speed / 6
//   13 shin R ground contact
//   14..23 lidar fractions, ray k at 1.5*k/10 rad from straight down towards
//          forward, length 160/30 m; 1.0 means no terrain within range.
// "L" is the leg created first (hip angle offset -0.05), "R" the second.
inline constexpr int kObsSize = 24;
inline constexpr int kLidarRays = 10;
inline constexpr int kObsHullAngle = 0;
inline constexpr int kObsHullAngularVel = 1;
inline constexpr int kObsVelX = 2;
inline constexpr int kObsVelY = 3;
inline constexpr int kObsLegBase[2] = {
    4, 9};  // + 0 hip angle, 1 hip speed, 2 knee, 3 knee speed, 4 contact
inline constexpr int kObsLidar = 14;

// Action layout (4 values, nominally in [-1, 1]): torque commands for
//   0 hip L, 1 knee L, 2 hip R, 3 knee R.
// The sign picks the motor's target speed (+-4 rad/s hips, +-6 knees, 0 for an
// exact 0) and |a| clipped to 1 scales the torque limit of 80 N m. Values
// outside [-1, 1] saturate; NaN and infinity are refused by the walker.
inline constexpr int kActionSize = 4;

using Observation = std::array<float, kObsSize>;
using Action = std::array<double, kActionSize>;
using Lidar = std::array<float, kLidarRays>;

// A body's state as Box2D stores it: origin position, angle, centre-of-mass
// linear velocity, angular velocity.
struct BodyState {
  float x = 0, y = 0, angle = 0, vx = 0, vy = 0, omega = 0;
};
struct JointState {
  float angle = 0;  // GetJointAngle()
  float speed = 0;  // GetJointSpeed()
};

Observation MakeObservation(const BodyState& hull, const std::array<JointState, 4>& joints,
                            const std::array<bool, 2>& shin_contact, const Lidar& lidar);

// 130 * x / 30 - 5 * |angle|: the potential whose difference is the reward.
double Shaping(float hull_x, float hull_angle);

struct RewardResult {
  double reward = 0;
  bool terminated = false;
};

// The reward of one step. `prev_shaping` is read and updated; it is empty only
// during reset()'s internal step, whose reward is then 0 before the costs.
RewardResult ComputeReward(float hull_x, float hull_angle, const Action& action, bool game_over,
                           std::optional<double>& prev_shaping);

}  // namespace strider::env
