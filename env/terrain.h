// The terrain as a value: what `_generate_terrain`, `_generate_clouds` and the
// initial-force draw of the reference's reset() produce (SEMANTICS.md section
// 11), bit-exact for a given (seed, variant). It knows nothing of Box2D: the
// walker builds its bodies from it, the renderer draws it, parity checks it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "env/constants.h"
#include "env/rng.h"

namespace strider::env {

struct Point {
  double x = 0;
  double y = 0;
  bool operator==(const Point&) const = default;
};

enum class ObstacleKind { kStump, kStair, kPitLeftWall, kPitRightWall };
const char* ObstacleKindName(ObstacleKind kind);  // "stump", "stair", ...

// A static polygon body (hardcore only), in creation order.
struct Obstacle {
  ObstacleKind kind = ObstacleKind::kStump;
  int i = 0;     // terrain index at which it was created
  int step = 0;  // stair block index (0-based); 0 for other kinds
  // The vertices in the order the reference assigns them to the shape (Box2D
  // reorders them into its convex hull when it builds the polygon).
  std::array<Point, 4> vertices{};
};

// A cloud: drawn only, but its 110 draws shift the stream before the force.
struct Cloud {
  std::array<Point, 5> poly{};
  double x1 = 0;  // min x of the polygon
  double x2 = 0;  // max x of the polygon
};

// One Generator call made while building the terrain, for parity traces.
struct RngCall {
  enum class Method { kUniform, kIntegers, kRandom } method = Method::kUniform;
  double low = 0;    // unused for kRandom
  double high = 0;   // unused for kRandom
  double value = 0;  // the result (an integer for kIntegers)
  std::string tag;   // where: "grass@21", "counter@19", "cloud3.v2.dx", "force", ...
};

struct Terrain {
  bool hardcore = false;
  std::array<double, kTerrainLength> x{};  // terrain_x
  std::array<double, kTerrainLength> y{};  // terrain_y
  std::vector<Obstacle> obstacles;         // creation order
  std::array<Cloud, 10> clouds{};
  double init_force_x = 0;  // the hull's initial force (fx, 0), drawn after the clouds
};

// Draws a terrain, the clouds and the initial force from `rng`, in the
// reference's exact call order. If `trace` is given, every call is appended.
Terrain GenerateTerrain(Generator& rng, bool hardcore, std::vector<RngCall>* trace = nullptr);

// The same from a fresh Generator seeded like `reset(seed=seed)`.
Terrain GenerateTerrain(uint64_t seed, bool hardcore);

}  // namespace strider::env
