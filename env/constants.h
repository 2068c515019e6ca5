// The reference environment's constants (SEMANTICS.md section 1). They are
// Python module constants there, so every expression built from them is
// evaluated in double; Box2D rounds a value to float only where it stores it.
#pragma once

namespace strider::env {

inline constexpr int kFps = 50;
inline constexpr double kScale = 30.0;
inline constexpr double kMotorsTorque = 80.0;
inline constexpr double kSpeedHip = 4.0;
inline constexpr double kSpeedKnee = 6.0;
inline constexpr double kLidarRange = 160.0 / kScale;
inline constexpr double kInitialRandom = 5.0;

inline constexpr double kLegDown = -8.0 / kScale;
inline constexpr double kLegW = 8.0 / kScale;
inline constexpr double kLegH = 34.0 / kScale;

inline constexpr double kViewportW = 600.0;
inline constexpr double kViewportH = 400.0;

inline constexpr double kTerrainStep = 14.0 / kScale;
inline constexpr int kTerrainLength = 200;  // terrain points; 199 ground edges
inline constexpr double kTerrainHeight = kViewportH / kScale / 4.0;
inline constexpr int kTerrainGrass = 10;
inline constexpr int kTerrainStartpad = 20;
inline constexpr double kFriction = 2.5;

// The hull's x past which the episode ends (compared in double with the f32 x).
inline constexpr double kFinishX = (kTerrainLength - kTerrainGrass) * kTerrainStep;
inline constexpr double kInitX = kTerrainStep * kTerrainStartpad / 2.0;
inline constexpr double kInitY = kTerrainHeight + 2.0 * kLegH;

// Box2D world step: dt = 1/50 (as float), 180 velocity and 60 position iterations.
inline constexpr float kTimeStep = static_cast<float>(1.0 / kFps);
inline constexpr int kVelocityIterations = 6 * 30;
inline constexpr int kPositionIterations = 2 * 30;

// TimeLimit of the registered environments (user steps after reset).
inline constexpr int kMaxStepsNormal = 1600;
inline constexpr int kMaxStepsHardcore = 2000;

// Return at which the environment counts as solved (mean over 100 episodes).
inline constexpr double kSolvedReturn = 300.0;

}  // namespace strider::env
