// Comparisons of Box2D objects with their golden descriptions: fixtures
// (shape, stored vertices, material, filter) and the static terrain bodies of
// a world in creation order. Box2D stores floats; every comparison is bitwise.
#pragma once

#include <vector>

#include <Box2D/Box2D.h>

#include "parity/golden_json.h"
#include "parity/parity_report.h"

namespace strider::parity {

// The static bodies' fixtures of a world in creation order: the obstacle
// polygons first, then the ground edges (env/bodies.h's order). Borrowed from
// the world, which must outlive them.
struct TerrainFixtures {
  std::vector<const b2Fixture*> obstacles;
  std::vector<const b2Fixture*> edges;
};
// Fails (as a mismatch in `group`) if the world's static bodies are not
// `obstacles` polygons followed by edges.
TerrainFixtures ReadTerrainFixtures(const b2World& world, size_t obstacles, CheckGroup& group);

// Compares whichever of shape, radius, density, friction, restitution,
// categoryBits, maskBits, groupIndex, isSensor, hasVertex0/3 (edges) and
// vertices_f32 (polygons) `golden` has.
void ExpectFixture(CheckGroup& group, const b2Fixture& fixture, const Field& golden);

// Compares Box2D's stored vertices (polygon: in its order; edge: vertex 1, 2)
// with a golden list of [x, y] f32 pairs.
void ExpectShapeVertices(CheckGroup& group, const b2Shape& shape, const Field& golden);

// Compares a vector with a golden [x, y] f32 pair.
void ExpectVec2(CheckGroup& group, b2Vec2 ours, const Field& golden);

}  // namespace strider::parity
