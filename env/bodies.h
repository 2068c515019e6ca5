// Builds the reference's Box2D bodies, fixtures and joints (SEMANTICS.md
// section 2) into a world: the static terrain, then the walker. The world owns
// everything; the handles returned are non-owning and live as long as it.
#pragma once

#include <array>
#include <vector>

#include <Box2D/Box2D.h>

#include "env/terrain.h"

namespace strider::env {

// Collision categories: walker parts collide only with terrain.
inline constexpr uint16_t kTerrainCategory = 0x0001;
inline constexpr uint16_t kWalkerCategory = 0x0020;

struct WalkerBodies {
  b2Body* hull = nullptr;
  // thigh L, shin L, thigh R, shin R (the reference's env.legs).
  std::array<b2Body*, 4> legs{};
  // hip L, knee L, hip R, knee R (the reference's env.joints).
  std::array<b2RevoluteJoint*, 4> joints{};
};

// Obstacle polygons in creation order, then the 199 ground edges (two-sided:
// b2EdgeShape::Set, no ghost vertices); returns the bodies in that order.
std::vector<b2Body*> CreateTerrainBodies(b2World& world, const Terrain& terrain);

// Hull, then for the L and R leg: thigh, hip joint, shin, knee joint. Applies
// the initial force (init_force_x, 0) to the hull's centre and wakes it.
WalkerBodies CreateWalker(b2World& world, double init_force_x);

}  // namespace strider::env
