// BipedalWalker-v3 and BipedalWalkerHardcore-v3 with the reference semantics
// (SEMANTICS.md), on the reference's own Box2D 2.3 (env/box2d.cmake): every
// trajectory is bit-identical to Gymnasium's from reset(seed).
//
// By default every reset builds a new b2World, so an episode depends only on
// its terrain, initial force and actions, as on a fresh gym.make, never on the
// episodes that ran before. The reference keeps one world for the env's life,
// which makes its later episodes depend on the earlier ones (section 14);
// WorldLifetime::kReused does the same, for the bits of one Gymnasium env
// reset again and again. Step() performs no heap allocation.
//
// Not thread-safe: one BipedalWalker per thread. Movable, not copyable.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "base/status.h"
#include "env/observation.h"
#include "env/rng.h"
#include "env/terrain.h"

class b2Body;
class b2World;

namespace strider::env {

class ContactDetector;
struct WalkerBodies;

// How long the walker's b2World lives (SEMANTICS.md section 14).
enum class WorldLifetime {
  // A new world at every reset: the episode is that of a fresh
  // gym.make(...).reset(seed=...), whatever ran before. Training and
  // evaluation use it, so that no result depends on a worker's history.
  kPerEpisode,
  // One world for the walker's life; each reset destroys the last episode's
  // bodies in the reference's order (_destroy(): listener off, terrain in
  // reverse, hull, legs) and builds the next in the same world, whose
  // broad-phase keeps its node pool: the bits of one Gymnasium env through
  // all its resets.
  kReused,
};

struct WalkerOptions {
  bool hardcore = false;      // stumps, stairs and pits (BipedalWalkerHardcore-v3)
  int max_episode_steps = 0;  // TimeLimit in user steps; 0 = 1600 normal, 2000 hardcore
  // Hardcore only: how often, how big and which obstacles (validated; the
  // default is the reference's terrain; see TerrainOptions).
  TerrainOptions terrain{};
  WorldLifetime world = WorldLifetime::kPerEpisode;
};

// The episode's TimeLimit under `options`: its own, or the registered one
// (1600 normal, 2000 hardcore). The one place that decides it.
int MaxEpisodeSteps(const WalkerOptions& options);

// Time spent inside b2World::Step, for the benchmarks (see set_profile).
struct StepProfile {
  double physics_seconds = 0;
  long long physics_steps = 0;
};

struct StepResult {
  Observation obs{};
  double reward = 0;
  bool terminated = false;  // fell (reward -100), left the map, or passed the finish line
  bool truncated = false;   // reached max_episode_steps
};

class BipedalWalker {
 public:
  explicit BipedalWalker(WalkerOptions options = {});
  ~BipedalWalker();
  BipedalWalker(BipedalWalker&&) noexcept;
  BipedalWalker& operator=(BipedalWalker&&) noexcept;

  // reset(seed=seed): a new Generator from `seed`, then terrain, clouds, force,
  // bodies, and the reference's internal zero-action step, whose observation
  // is returned.
  Observation Reset(uint64_t seed);
  // reset() without a seed: continues the Generator of the last seeded reset
  // (a seed of 0 if there was none), as the reference's RNG carries on.
  Observation Reset();
  // An episode on a given terrain and initial force (terrain.init_force_x).
  Observation ResetWithTerrain(const Terrain& terrain);

  // One user step. Fails, changing nothing, if an action entry is NaN or
  // infinite; out-of-range entries saturate the torque as in the reference.
  // Requires a previous Reset.
  StatusOr<StepResult> Step(const Action& action);

  // The terrain options of the episodes from the next Reset on (validated).
  void set_terrain_options(const TerrainOptions& terrain) { options_.terrain = terrain; }

  // --- State, for parity checks, rendering and tests. ---
  const WalkerOptions& options() const { return options_; }
  int max_episode_steps() const;
  const Terrain& terrain() const { return terrain_; }
  int elapsed_steps() const { return elapsed_steps_; }
  bool game_over() const;
  std::array<bool, 2> shin_contact() const;  // obs[8], obs[13]
  bool hull_awake() const;
  std::optional<double> prev_shaping() const { return prev_shaping_; }
  // hull, thigh L, shin L, thigh R, shin R.
  std::array<BodyState, 5> body_states() const;
  // The same, just before reset()'s internal step.
  const std::array<BodyState, 5>& prestep_states() const { return prestep_; }
  std::array<JointState, 4> joint_states() const;
  const WalkerBodies& bodies() const { return *bodies_; }
  const b2World& world() const { return *world_; }
  // The 10 rays cast from an arbitrary hull origin against this terrain.
  Lidar CastLidarFrom(float x, float y) const;
  // Times every b2World::Step into `profile` (borrowed; nullptr to stop).
  void set_profile(StepProfile* profile) { profile_ = profile; }

 private:
  Observation BuildEpisode();
  // Destroys the last episode's bodies (kReused) or the world (kPerEpisode).
  void ClearEpisode();
  StepResult StepPhysics(const Action& action);

  WalkerOptions options_;
  Generator rng_;
  Terrain terrain_;
  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> terrain_bodies_;  // in creation order
  std::unique_ptr<WalkerBodies> bodies_;
  std::unique_ptr<ContactDetector> contacts_;
  std::optional<double> prev_shaping_;
  std::array<BodyState, 5> prestep_{};
  int elapsed_steps_ = 0;
  StepProfile* profile_ = nullptr;
};

// Checks that every action entry is finite; the error names the first bad one.
Status ValidateAction(const Action& action);

}  // namespace strider::env
