// Parity of terrain generation (env/terrain.h) and of the static Box2D bodies
// built from it (env/bodies.h): `type:"terrain"` lines, and the `terrain`
// object of trajectory reset lines. Everything here must match exactly.
#pragma once

#include <vector>

#include "env/terrain.h"
#include "parity/golden_json.h"
#include "parity/parity_box2d.h"
#include "parity/parity_report.h"

namespace strider::parity {

// Compares `ours` and the world's fixtures built from it with a golden terrain
// object: terrain_x, terrain_y and obstacles (kind, i, step, input_vertices,
// and where present vertices_f32 and fixture parameters), and where present
// ground_edges (fixture and vertices_f32), terrain_poly and clouds.
void ExpectTerrain(CheckGroup& group, const env::Terrain& ours, const TerrainFixtures& fixtures,
                   const Field& golden);

// Compares a traced call sequence with a golden rng_trace (every call's method,
// low, high, value and tag).
void ExpectRngTrace(CheckGroup& group, const std::vector<env::RngCall>& ours, const Field& golden);

// Compares the call counts of a trace with a golden rng_calls_in_reset object
// (uniform, random, integers_drawing, integers_no_draw).
void ExpectRngCallCounts(CheckGroup& group, const std::vector<env::RngCall>& ours,
                         const Field& golden);

// Checks one terrain line: groups "rng" (pool, seeded state, trace, final
// state) and "terrain" (profile, obstacles, Box2D shapes, initial force).
void CheckTerrainCase(const Field& root, CaseReport& report);

// The terrain a golden terrain object describes (profile and obstacles; no
// clouds), with the given initial force; for checks from recorded state.
env::Terrain TerrainFromGolden(const Field& golden, bool hardcore, double init_force_x);

}  // namespace strider::parity
