#include "env/terrain.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include "base/enum_names.h"

namespace strider::env {
namespace {

enum State { kGrass = 0, kStump = 1, kStairs = 2, kPit = 3, kNumStates = 4 };

// Wraps the Generator so that each call can be traced with its tag.
class TracedRng {
 public:
  TracedRng(Generator& rng, std::vector<RngCall>* trace) : rng_(rng), trace_(trace) {}

  double Uniform(double low, double high, const char* what, int index) {
    const double v = rng_.Uniform(low, high);
    Record(RngCall::Method::kUniform, low, high, v, what, index);
    return v;
  }
  double Random(const char* what, int index) {
    const double v = rng_.Random();
    Record(RngCall::Method::kRandom, 0, 0, v, what, index);
    return v;
  }
  int64_t Integers(int64_t low, int64_t high, const char* what, int index) {
    const int64_t v = rng_.Integers(low, high);
    Record(RngCall::Method::kIntegers, static_cast<double>(low), static_cast<double>(high),
           static_cast<double>(v), what, index);
    return v;
  }

 private:
  // Tags "what@index" for terrain calls, or `what` alone when index < 0.
  void Record(RngCall::Method method, double low, double high, double value, const char* what,
              int index) {
    if (trace_ == nullptr) return;
    std::string tag = what;
    // Not `"@" + std::to_string(index)`: GCC 12 warns falsely on it (-Wrestrict,
    // GCC bug 105651), which -Werror would fail.
    if (index >= 0) tag.append("@").append(std::to_string(index));
    trace_->push_back(RngCall{method, low, high, value, std::move(tag)});
  }
  Generator& rng_;
  std::vector<RngCall>* trace_;
};

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

// The kind of an obstacle slot: the reference's draw with every kind allowed,
// else a uniform draw among the allowed ones (TerrainOptions).
int DrawObstacleState(TracedRng& rng, uint32_t mask, int i) {
  if (mask == kAllObstacles) return static_cast<int>(rng.Integers(1, kNumStates, "state", i));
  std::array<int, kNumStates - 1> allowed{};
  int count = 0;
  for (int state = kStump; state < kNumStates; ++state) {
    if (mask & (1u << (state - 1))) allowed[static_cast<size_t>(count++)] = state;
  }
  return allowed[static_cast<size_t>(rng.Integers(0, count, "state", i))];
}

// Whether obstacle slot k keeps its obstacle at this difficulty: a fraction
// d of the slots, spread evenly (TerrainOptions).
bool KeepSlot(int k, double difficulty) {
  if (difficulty >= 1.0) return true;
  return std::floor((k + 1) * difficulty) > std::floor(k * difficulty);
}

// Every expression below keeps the reference's evaluation order and int/double
// mix (Python ints times doubles), so the doubles come out bit-identical.
// At the default options every scale factor below is 1.0, and x * 1.0 == x
// exactly, so the reference's values come out unchanged.
void GenerateProfile(TracedRng& rng, bool hardcore, const TerrainOptions& options, Terrain& t) {
  constexpr double kStep = kTerrainStep;
  const double size = options.difficulty;  // obstacle height, rise and depth factor
  int state = kGrass;
  double velocity = 0.0;
  double y = kTerrainHeight;
  int64_t counter = kTerrainStartpad;
  bool oneshot = false;
  int64_t stair_steps = 0, stair_width = 0, stair_height = 0;
  double original_y = 0;
  double pit_depth = 0;
  int slot = 0;  // obstacle slots so far
  auto add = [&t](ObstacleKind kind, int i, int step, std::array<Point, 4> v) {
    t.obstacles.push_back(Obstacle{kind, i, step, v});
  };

  for (int i = 0; i < kTerrainLength; ++i) {
    const double x = i * kStep;
    t.x[i] = x;
    if (state == kGrass && !oneshot) {
      velocity = 0.8 * velocity + 0.01 * Sign(kTerrainHeight - y);
      if (i > kTerrainStartpad) velocity += rng.Uniform(-1, 1, "grass", i) / kScale;
      y += velocity;
    } else if (state == kPit && oneshot) {
      counter = rng.Integers(3, 5, "pit", i);
      if (size < 1.0) {  // the gap between the walls is counter - 1 steps
        counter = 1 + std::max<int64_t>(1, std::lround(static_cast<double>(counter - 1) * size));
      }
      pit_depth = 4 * kStep * size;
      const std::array<Point, 4> poly{Point{x, y}, Point{x + kStep, y},
                                      Point{x + kStep, y - pit_depth}, Point{x, y - pit_depth}};
      add(ObstacleKind::kPitLeftWall, i, 0, poly);
      std::array<Point, 4> right = poly;
      for (Point& p : right) p.x = p.x + kStep * static_cast<double>(counter);
      add(ObstacleKind::kPitRightWall, i, 0, right);
      counter += 2;
      original_y = y;
    } else if (state == kPit && !oneshot) {
      y = original_y;
      if (counter > 1) y -= pit_depth;
    } else if (state == kStump && oneshot) {
      counter = rng.Integers(1, 3, "stump", i);
      const double c = static_cast<double>(counter);
      const double height = c * kStep * size;
      add(ObstacleKind::kStump, i, 0,
          {Point{x, y}, Point{x + c * kStep, y}, Point{x + c * kStep, y + height},
           Point{x, y + height}});
    } else if (state == kStairs && oneshot) {
      stair_height = rng.Random("stair_dir", i) > 0.5 ? +1 : -1;
      stair_width = rng.Integers(4, 5, "stair_width", i);
      stair_steps = rng.Integers(3, 5, "stair_steps", i);
      original_y = y;
      for (int64_t s = 0; s < stair_steps; ++s) {
        const auto x0 = static_cast<double>(s * stair_width);
        const auto x1 = static_cast<double>((1 + s) * stair_width);
        const double y0 = static_cast<double>(s * stair_height) * size;
        const double y1 = size < 1.0 ? y0 - 1 : static_cast<double>(-1 + s * stair_height);
        add(ObstacleKind::kStair, i, static_cast<int>(s),
            {Point{x + x0 * kStep, y + y0 * kStep}, Point{x + x1 * kStep, y + y0 * kStep},
             Point{x + x1 * kStep, y + y1 * kStep}, Point{x + x0 * kStep, y + y1 * kStep}});
      }
      counter = stair_steps * stair_width;
    } else if (state == kStairs && !oneshot) {
      const auto s = static_cast<double>(stair_steps * stair_width - counter - stair_height);
      const double n = s / static_cast<double>(stair_width);
      y = original_y + (n * static_cast<double>(stair_height) * size) * kStep;
    }
    oneshot = false;
    t.y[i] = y;
    counter -= 1;
    if (counter == 0) {
      counter = rng.Integers(kTerrainGrass / 2, kTerrainGrass, "counter", i);
      if (state == kGrass && hardcore) {
        state = DrawObstacleState(rng, options.obstacles, i);
        if (!KeepSlot(slot++, options.difficulty)) state = kGrass;
      } else {
        state = kGrass;
      }
      oneshot = true;
    }
  }
}

void GenerateClouds(TracedRng& rng, Terrain& t) {
  for (int c = 0; c < static_cast<int>(t.clouds.size()); ++c) {
    const std::string name = "cloud" + std::to_string(c);
    const double x = rng.Uniform(0, kTerrainLength, (name + ".x").c_str(), -1) * kTerrainStep;
    const double y = kViewportH / kScale * 3 / 4;
    Cloud& cloud = t.clouds[c];
    for (int a = 0; a < 5; ++a) {
      const std::string v = name + ".v" + std::to_string(a);
      const double angle = 3.14 * 2 * a / 5;
      const double px = x + 15 * kTerrainStep * std::sin(angle) +
                        rng.Uniform(0, 5 * kTerrainStep, (v + ".dx").c_str(), -1);
      const double py = y + 5 * kTerrainStep * std::cos(angle) +
                        rng.Uniform(0, 5 * kTerrainStep, (v + ".dy").c_str(), -1);
      cloud.poly[a] = Point{px, py};
    }
    const auto [lo, hi] = std::minmax_element(cloud.poly.begin(), cloud.poly.end(),
                                              [](Point p, Point q) { return p.x < q.x; });
    cloud.x1 = lo->x;
    cloud.x2 = hi->x;
  }
}

}  // namespace

const char* ObstacleKindName(ObstacleKind kind) {
  static constexpr EnumName<ObstacleKind> kNames[] = {
      {ObstacleKind::kStump, "stump"},
      {ObstacleKind::kStair, "stair"},
      {ObstacleKind::kPitLeftWall, "pit_left_wall"},
      {ObstacleKind::kPitRightWall, "pit_right_wall"},
  };
  return NameOf(kNames, kind);
}

Status ValidateTerrainOptions(const TerrainOptions& o) {
  if (!(o.difficulty >= 0.0 && o.difficulty <= 1.0)) {
    return Status::InvalidArgument(
        "terrain difficulty must be in [0, 1] (1 = the reference's obstacles)");
  }
  if (o.obstacles == 0 || (o.obstacles & ~kAllObstacles) != 0) {
    return Status::InvalidArgument(
        "terrain obstacles must name one or more of stump, stairs and pit (mask 1..7)");
  }
  return Status::Ok();
}

namespace {

constexpr EnumName<uint32_t> kObstacleBitNames[] = {
    {kStumpBit, "stump"},
    {kStairsBit, "stairs"},
    {kPitBit, "pit"},
};

}  // namespace

const char* ObstacleMaskName(uint32_t bit) { return NameOf(kObstacleBitNames, bit); }

std::optional<uint32_t> ObstacleBitFromName(std::string_view name) {
  return ValueOf(kObstacleBitNames, name);
}

std::string ObstacleMaskToString(uint32_t mask) {
  std::string out;
  for (uint32_t bit : {kStumpBit, kStairsBit, kPitBit}) {
    if ((mask & bit) == 0) continue;
    if (!out.empty()) out += ',';
    out += ObstacleMaskName(bit);
  }
  return out;
}

StatusOr<uint32_t> ParseObstacleMask(std::string_view csv) {
  if (csv == "all") return kAllObstacles;
  uint32_t mask = 0;
  size_t begin = 0;
  while (begin <= csv.size()) {
    const size_t end = std::min(csv.find(',', begin), csv.size());
    const std::string_view name = csv.substr(begin, end - begin);
    const auto bit = ObstacleBitFromName(name);
    if (!bit) {
      return Status::InvalidArgument("unknown obstacle kind '" + std::string(name) + "' in '" +
                                     std::string(csv) +
                                     "'; write stump, stairs, pit (comma-separated) or all");
    }
    mask |= *bit;
    begin = end + 1;
  }
  return mask;
}

Terrain GenerateTerrain(Generator& rng, bool hardcore, std::vector<RngCall>* trace) {
  return GenerateTerrain(rng, hardcore, TerrainOptions{}, trace);
}

Terrain GenerateTerrain(Generator& rng, bool hardcore, const TerrainOptions& options,
                        std::vector<RngCall>* trace) {
  assert(ValidateTerrainOptions(options).ok());
  Terrain t;
  t.hardcore = hardcore;
  TracedRng traced(rng, trace);
  GenerateProfile(traced, hardcore, options, t);
  GenerateClouds(traced, t);
  t.init_force_x = traced.Uniform(-kInitialRandom, kInitialRandom, "force", -1);
  return t;
}

Terrain GenerateTerrain(uint64_t seed, bool hardcore, const TerrainOptions& options) {
  Generator rng(seed);
  return GenerateTerrain(rng, hardcore, options);
}

}  // namespace strider::env
