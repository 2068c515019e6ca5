// The terrain as a value: what `_generate_terrain`, `_generate_clouds` and the
// initial-force draw of the reference's reset() produce (SEMANTICS.md section
// 11), bit-exact for a given (seed, variant). It knows nothing of Box2D: the
// walker builds its bodies from it, the renderer draws it, parity checks it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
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

// The obstacle kinds a hardcore course may hold, as mask bits.
inline constexpr uint32_t kStumpBit = 1u << 0;
inline constexpr uint32_t kStairsBit = 1u << 1;
inline constexpr uint32_t kPitBit = 1u << 2;
inline constexpr uint32_t kAllObstacles = kStumpBit | kStairsBit | kPitBit;

// A modified hardcore course, for training curricula and for tests; the
// defaults are the reference's BipedalWalkerHardcore-v3 terrain, bit for bit,
// drawing exactly the reference's random numbers. Normal terrain has no
// obstacles and ignores these options.
//
// `difficulty` d in [0, 1] scales how often and how big the obstacles are:
// - How often: the reference's course is grass stretches (5..9 points) and
//   obstacle slots, one after the other; slot k (0 = the first, at point 20)
//   keeps its obstacle iff floor((k+1) d) > floor(k d), a fraction d of the
//   slots spread evenly (d = 1 keeps every one, d = 0 none, d = 0.5 every
//   second from the second). A dropped slot is grass of the length the
//   reference drew for the slot (5..9 points) and its obstacle's draws are not
//   made, so the rest of the course differs from the reference's.
// - How big: stumps keep their width (1 or 2 steps) with d times the height;
//   stairs keep their 4-step treads and 1-step thick blocks with d times the
//   rise; pits are d times as deep (walls included), and their gap between
//   the two 1-step walls is max(1, round(d * gap)) steps (the reference's 2
//   or 3). Obstacles exist only from slot k = ceil(1/d) - 1 on, and a course
//   has fewer than 40 slots (each takes 5 points or more of the 180 after
//   the start pad), so an obstacle is never scaled below 1/40 (Box2D's
//   polygons stay well-formed).
// `obstacles` (a non-empty mask of the k* bits above) limits the kinds: with
// all three the slot's kind is the reference's draw integers(1, 4); with
// fewer it is drawn uniformly among the allowed ones, integers(0, count),
// which draws nothing for a single kind.
struct TerrainOptions {
  double difficulty = 1.0;             // in [0, 1]; 1 = the reference's obstacles
  uint32_t obstacles = kAllObstacles;  // kinds that may appear; a non-empty subset
  bool operator==(const TerrainOptions&) const = default;
  // True for the unmodified reference terrain.
  bool reference() const { return difficulty == 1.0 && obstacles == kAllObstacles; }
};

// Checks the ranges; the error names the field and what is allowed.
Status ValidateTerrainOptions(const TerrainOptions& options);

// "stump", "stairs", "pit" and back; the mask as a comma-separated list of
// those names, in that order ("stump,stairs,pit" for all).
const char* ObstacleMaskName(uint32_t bit);
std::optional<uint32_t> ObstacleBitFromName(std::string_view name);
std::string ObstacleMaskToString(uint32_t mask);
// "stump,pit" (or "all"); the error names the bad entry and the known names.
StatusOr<uint32_t> ParseObstacleMask(std::string_view csv);

// Draws a terrain, the clouds and the initial force from `rng`, in the
// reference's exact call order. If `trace` is given, every call is appended.
Terrain GenerateTerrain(Generator& rng, bool hardcore, std::vector<RngCall>* trace = nullptr);
// The same on a modified course (validated options; see TerrainOptions).
Terrain GenerateTerrain(Generator& rng, bool hardcore, const TerrainOptions& options,
                        std::vector<RngCall>* trace = nullptr);

// The same from a fresh Generator seeded like `reset(seed=seed)`.
Terrain GenerateTerrain(uint64_t seed, bool hardcore, const TerrainOptions& options = {});

}  // namespace strider::env
